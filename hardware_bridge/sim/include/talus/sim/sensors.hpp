#pragma once
// Generic sensor models, reusable by any plant simulator (SEA orthosis, cable orthosis).
// All are allocation-free after construction and deterministic for a given seed.
//
//   QuadratureEncoder   lines/rev x 4 edges, angle <-> counts            (thesis §3.2, ch. 5)
//   Adc                 N bits, rails, quantisation, seeded Gaussian noise
//   Fsr402              Interlink FSR 402 typical R(F) curve + divider  (thesis §5, Fig. 5.4)
//   MovingMean          fixed ring buffer mean filter                   (thesis ch. 5)
//   VelocityEstimator   finite difference + moving mean                 (thesis ch. 5)

#include <array>
#include <cstddef>
#include <cstdint>

#include "talus/sim/rng.hpp"

namespace talus::sim {

// ---------------------------------------------------------------- quadrature encoder
struct QuadratureEncoderParams {
  // Maxon "Encoder MR, Type L, 1024 CT" (thesis Table 3.1): 1024 counts per turn per channel.
  double lines_per_rev = 1024.0;
  // A/B quadrature decoded on every edge (x4), as the NI 9505 / FPGA counter does.
  int edges_per_line = 4;
};

class QuadratureEncoder {
 public:
  explicit QuadratureEncoder(const QuadratureEncoderParams& p = {});

  // Counter value for a shaft angle. Edges are placed at (k + 1/2) * resolution, i.e. the
  // count is round(angle / resolution): a zero-mean quantisation error within +-1/2 count.
  // (Which phase the counter starts in is arbitrary on real hardware.)
  std::int64_t count(double angle_rad) const;
  double angle_from_count(std::int64_t count) const;  // count * resolution
  double resolution_rad() const { return resolution_rad_; }
  double counts_per_rev() const { return counts_per_rev_; }

 private:
  double counts_per_rev_;
  double resolution_rad_;
};

// ---------------------------------------------------------------- ADC
struct AdcParams {
  int bits = 12;             // NI 9381: 12-bit analog inputs
  double v_min_v = 0.0;      // lower rail (code 0)
  double v_max_v = 5.0;      // upper rail; NI 9381 AI range 0-5 V
  double noise_rms_v = 0.0;  // white Gaussian input-referred noise, 1 sigma
};

class Adc {
 public:
  Adc(const AdcParams& p, std::uint64_t seed);

  // Converts one input sample: adds noise (if enabled), clips at the rails, quantises.
  // lsb = (v_max - v_min) / 2^bits; code = round((v - v_min) / lsb) clipped to
  // [0, 2^bits - 1]; code_to_volts(code) = v_min + code * lsb.
  std::uint32_t sample(double v_in) { return quantize(add_noise_and_clip(v_in)); }
  // The two halves of sample(), for callers that need the analogue value as well.
  double add_noise_and_clip(double v_in);  // draws one noise sample if noise is enabled
  std::uint32_t quantize(double v) const;  // no noise
  double code_to_volts(std::uint32_t code) const;

  double lsb_v() const { return lsb_v_; }
  std::uint32_t max_code() const { return max_code_; }
  void set_noise_enabled(bool on) { noise_enabled_ = on; }
  bool noise_enabled() const { return noise_enabled_; }
  void reseed(std::uint64_t seed) { rng_.reseed(seed); }

 private:
  AdcParams p_;
  double lsb_v_;
  std::uint32_t max_code_;
  bool noise_enabled_ = true;
  GaussianRng rng_;
};

// ---------------------------------------------------------------- FSR 402 + divider
// Typical resistance-vs-force curve of the Interlink FSR 402 (datasheet "Figure 1 - Force
// Curve", P/N 30-81794; the same points are tabulated in Adafruit's FSR guide), interpolated
// linearly in log10(F) - log10(R):
//     F [N]   0.1     0.2     1      10     100
//     R [Ohm] 100k    30k     6k     1k     250
// Below the actuation force (0.1 N, datasheet) the sensor is open: 10 MOhm (datasheet
// "non-actuated resistance"). Above 100 N the film saturates: R stays at 250 Ohm.
// Divider (datasheet application circuit, thesis Fig. 5.4 with a 10 kOhm fixed resistor):
//     V_out = V_supply * R_m / (R_m + R_fsr)     (rises with force)
struct Fsr402Params {
  double measuring_resistor_ohm = 10.0e3;  // thesis §5: 10 kOhm fixed resistor
  double supply_v = 5.0;                   // thesis §5: 5 V from the NI 9381 AO
  double actuation_force_n = 0.1;          // datasheet actuation force
  double open_resistance_ohm = 10.0e6;     // datasheet non-actuated resistance
};

class Fsr402 {
 public:
  explicit Fsr402(const Fsr402Params& p = {}) : p_(p) {}

  double resistance_ohm(double force_n) const;
  double divider_voltage(double force_n) const;
  // Inverse of the curve (for load estimation from a measured voltage). Returns 0 below the
  // actuation voltage and saturates at the top of the table (100 N).
  double force_from_voltage(double v_out) const;
  const Fsr402Params& params() const { return p_; }

 private:
  Fsr402Params p_;
};

// ---------------------------------------------------------------- moving mean
inline constexpr std::size_t kMaxFilterWindow = 256;

class MovingMean {
 public:
  explicit MovingMean(std::size_t window = 1);  // window clamped to [1, kMaxFilterWindow]

  // Pushes one sample and returns the mean of the last min(count, window) samples.
  double push(double x);
  void reset();
  std::size_t window() const { return window_; }
  bool full() const { return count_ >= window_; }

 private:
  std::array<double, kMaxFilterWindow> buf_{};
  std::size_t window_;
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::size_t since_resum_ = 0;
  double sum_ = 0.0;
};

// ---------------------------------------------------------------- velocity estimator
// Thesis ch. 5: motor velocity from "the number of clock ticks between loop increments and
// mean filtering" (difference quotient with the measured tick interval, then a mean filter);
// spring displacement "mean filtered", then "differentiated".
enum class VelocityOrder {
  DifferenceThenMean,  // v = mean_N( (x_k - x_{k-1}) / dt_k )      (encoder path)
  MeanThenDifference,  // v = (xf_k - xf_{k-1}) / dt_k, xf = mean_N(x) (potentiometer path)
};

struct VelocityEstimatorParams {
  std::size_t window = 10;  // samples; not given in the thesis (see docs/backends/sim-sea.md)
  VelocityOrder order = VelocityOrder::DifferenceThenMean;
};

class VelocityEstimator {
 public:
  explicit VelocityEstimator(const VelocityEstimatorParams& p = {});

  // Feeds a position sample taken dt_s after the previous one; returns the velocity
  // estimate. The first call (no previous sample) returns 0. dt_s <= 0 repeats the last value.
  double update(double position, double dt_s);
  // Mean-filtered position (MeanThenDifference only; else the raw last sample).
  double filtered_position() const { return last_filtered_; }
  void reset();

 private:
  VelocityEstimatorParams p_;
  MovingMean mean_;
  bool primed_ = false;
  double last_position_ = 0.0;
  double last_filtered_ = 0.0;
  double last_velocity_ = 0.0;
};

}  // namespace talus::sim
