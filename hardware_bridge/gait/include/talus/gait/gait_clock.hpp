#pragma once
// Gait clock: advances the gait phase by dt and counts strides (heel strikes).
//
// Appendix C counts strides with `if rem(i*dt, stride) == 0`, which only fires when the stride
// period is an exact floating-point multiple of i*dt (it misses e.g. T = 0.7 s, dt = 1e-5 s and
// every T that is not a multiple of dt). This clock instead keeps the time since the last heel
// strike with compensated (Kahan) summation and wraps it whenever it reaches the current period
// (tolerance 1e-6 dt, so exact multiples land on the tick itself); the surplus time is carried
// into the next stride, so phase never drifts and no stride is skipped even if dt > T.
#include <cstdint>
#include <vector>

namespace talus::gait {

// Sequence of stride periods. Stride k uses periods_s[k] while k < size; afterwards the sequence
// repeats from the start when `repeat`, else the last period is held.
struct StrideSchedule {
  std::vector<double> periods_s{1.0};
  bool repeat = true;

  static StrideSchedule constant(double period_s) { return StrideSchedule{{period_s}, true}; }
  double period(std::int64_t stride_index) const;
};

// Stride-to-stride variability: `count` periods ~ N(mean, (cv*mean)^2), clipped to
// mean*(1 +- 3cv) and to [min_s, max_s] (default 1.0 .. 1/0.6 s, i.e. 0.6 - 1.0 Hz stride frequency).
// Deterministic for a given seed (std::mt19937_64).
StrideSchedule varying_strides(double mean_period_s, double cv, int count, std::uint64_t seed, double min_s = 1.0,
                               double max_s = 1.0 / 0.6);

struct GaitPhase {
  std::int64_t stride_index = 0;  // completed strides (heel strikes after the first)
  double phase = 0.0;             // time since heel strike / current period, [0, 1)
  double period_s = 1.0;          // current stride period
  double time_in_stride_s = 0.0;
  double time_s = 0.0;  // since start
};

class GaitClock {
 public:
  // Allocates (copies the schedule); advance() does not allocate.
  explicit GaitClock(StrideSchedule schedule, double start_phase = 0.0);

  // Advance by dt_s; returns the number of heel strikes crossed during this step (usually 0 or 1).
  int advance(double dt_s);

  const GaitPhase& state() const { return state_; }
  double phase() const { return state_.phase; }
  double period_s() const { return state_.period_s; }
  std::int64_t stride_index() const { return state_.stride_index; }
  double time_s() const { return state_.time_s; }

 private:
  StrideSchedule schedule_;
  GaitPhase state_;
  double in_stride_comp_ = 0.0;  // Kahan compensation terms
  double time_comp_ = 0.0;
};

}  // namespace talus::gait
