#include "talus/sim/sensors.hpp"

#include <algorithm>
#include <cmath>

namespace talus::sim {

namespace {
constexpr double kTwoPi = 6.283185307179586;
}

double GaussianRng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double r = std::sqrt(-2.0 * std::log(uniform01()));
  const double phi = kTwoPi * uniform01();
  spare_ = r * std::sin(phi);
  has_spare_ = true;
  return r * std::cos(phi);
}

// ---------------------------------------------------------------- encoder
QuadratureEncoder::QuadratureEncoder(const QuadratureEncoderParams& p)
    : counts_per_rev_(p.lines_per_rev * std::max(1, p.edges_per_line)), resolution_rad_(kTwoPi / counts_per_rev_) {}

std::int64_t QuadratureEncoder::count(double angle_rad) const {
  return static_cast<std::int64_t>(std::llround(angle_rad / resolution_rad_));
}

double QuadratureEncoder::angle_from_count(std::int64_t count) const {
  return static_cast<double>(count) * resolution_rad_;
}

// ---------------------------------------------------------------- ADC
Adc::Adc(const AdcParams& p, std::uint64_t seed)
    : p_(p),
      lsb_v_((p.v_max_v - p.v_min_v) / std::ldexp(1.0, std::clamp(p.bits, 1, 31))),
      max_code_(static_cast<std::uint32_t>(std::ldexp(1.0, std::clamp(p.bits, 1, 31)) - 1.0)),
      rng_(seed) {}

double Adc::add_noise_and_clip(double v_in) {
  double v = v_in;
  if (noise_enabled_ && p_.noise_rms_v > 0.0) v += p_.noise_rms_v * rng_.normal();
  return std::clamp(v, p_.v_min_v, p_.v_max_v);
}

std::uint32_t Adc::quantize(double v) const {
  const double code = std::nearbyint((v - p_.v_min_v) / lsb_v_);
  return static_cast<std::uint32_t>(std::clamp(code, 0.0, static_cast<double>(max_code_)));
}

double Adc::code_to_volts(std::uint32_t code) const { return p_.v_min_v + static_cast<double>(code) * lsb_v_; }

// ---------------------------------------------------------------- FSR 402
namespace {
// FSR 402 typical curve, log10 of (force [N], resistance [Ohm]); see sensors.hpp.
constexpr std::array<double, 5> kLogF = {-1.0, -0.69897, 0.0, 1.0, 2.0};
constexpr std::array<double, 5> kLogR = {5.0, 4.47712, 3.77815, 3.0, 2.39794};
}  // namespace

double Fsr402::resistance_ohm(double force_n) const {
  if (!(force_n >= p_.actuation_force_n)) return p_.open_resistance_ohm;  // also NaN
  const double lf = std::log10(force_n);
  if (lf <= kLogF.front()) return std::pow(10.0, kLogR.front());
  if (lf >= kLogF.back()) return std::pow(10.0, kLogR.back());
  std::size_t i = 1;
  while (lf > kLogF[i]) ++i;
  const double t = (lf - kLogF[i - 1]) / (kLogF[i] - kLogF[i - 1]);
  return std::pow(10.0, kLogR[i - 1] + t * (kLogR[i] - kLogR[i - 1]));
}

double Fsr402::divider_voltage(double force_n) const {
  const double r = resistance_ohm(force_n);
  return p_.supply_v * p_.measuring_resistor_ohm / (p_.measuring_resistor_ohm + r);
}

double Fsr402::force_from_voltage(double v_out) const {
  if (!(v_out > 0.0)) return 0.0;
  if (v_out >= p_.supply_v) return std::pow(10.0, kLogF.back());
  const double r = p_.measuring_resistor_ohm * (p_.supply_v - v_out) / v_out;
  const double lr = std::log10(r);
  if (lr > kLogR.front()) return 0.0;  // below actuation: no load detected
  if (lr <= kLogR.back()) return std::pow(10.0, kLogF.back());
  std::size_t i = 1;
  while (lr < kLogR[i]) ++i;  // kLogR is decreasing
  const double t = (lr - kLogR[i - 1]) / (kLogR[i] - kLogR[i - 1]);
  return std::pow(10.0, kLogF[i - 1] + t * (kLogF[i] - kLogF[i - 1]));
}

// ---------------------------------------------------------------- moving mean
MovingMean::MovingMean(std::size_t window) : window_(std::clamp<std::size_t>(window, 1, kMaxFilterWindow)) {}

void MovingMean::reset() {
  head_ = 0;
  count_ = 0;
  since_resum_ = 0;
  sum_ = 0.0;
}

double MovingMean::push(double x) {
  if (count_ >= window_) {
    sum_ -= buf_[head_];
  } else {
    ++count_;
  }
  buf_[head_] = x;
  sum_ += x;
  head_ = (head_ + 1) % window_;
  // Re-sum once per window length so rounding errors of the running sum cannot drift.
  if (++since_resum_ >= window_) {
    since_resum_ = 0;
    double s = 0.0;
    for (std::size_t k = 0; k < count_; ++k) s += buf_[k];
    sum_ = s;
  }
  return sum_ / static_cast<double>(count_);
}

// ---------------------------------------------------------------- velocity estimator
VelocityEstimator::VelocityEstimator(const VelocityEstimatorParams& p) : p_(p), mean_(p.window) {}

void VelocityEstimator::reset() {
  mean_.reset();
  primed_ = false;
  last_position_ = last_filtered_ = last_velocity_ = 0.0;
}

double VelocityEstimator::update(double position, double dt_s) {
  if (p_.order == VelocityOrder::MeanThenDifference) {
    const double xf = mean_.push(position);
    if (primed_ && dt_s > 0.0) last_velocity_ = (xf - last_filtered_) / dt_s;
    last_filtered_ = xf;
  } else {
    if (primed_ && dt_s > 0.0) last_velocity_ = mean_.push((position - last_position_) / dt_s);
    last_filtered_ = position;
  }
  primed_ = true;
  last_position_ = position;
  return last_velocity_;
}

}  // namespace talus::sim
