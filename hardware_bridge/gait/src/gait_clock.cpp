#include "talus/gait/gait_clock.hpp"

#include <algorithm>
#include <random>
#include <stdexcept>

namespace talus::gait {

double StrideSchedule::period(std::int64_t k) const {
  const auto n = static_cast<std::int64_t>(periods_s.size());
  if (k < n) return periods_s[static_cast<std::size_t>(k)];
  return repeat ? periods_s[static_cast<std::size_t>(k % n)] : periods_s.back();
}

StrideSchedule varying_strides(double mean_period_s, double cv, int count, std::uint64_t seed, double min_s,
                               double max_s) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  StrideSchedule s;
  s.periods_s.clear();
  s.repeat = true;
  const double lo = std::max(min_s, mean_period_s * (1.0 - 3.0 * cv));
  const double hi = std::min(max_s, mean_period_s * (1.0 + 3.0 * cv));
  for (int i = 0; i < count; ++i) {
    s.periods_s.push_back(std::clamp(mean_period_s * (1.0 + cv * n01(rng)), lo, hi));
  }
  return s;
}

namespace {
inline void kahan_add(double& sum, double& comp, double x) {
  const double y = x - comp;
  const double t = sum + y;
  comp = (t - sum) - y;
  sum = t;
}
}  // namespace

GaitClock::GaitClock(StrideSchedule schedule, double start_phase) : schedule_(std::move(schedule)) {
  if (schedule_.periods_s.empty()) throw std::invalid_argument("GaitClock: empty stride schedule");
  for (double p : schedule_.periods_s) {
    if (!(p > 0.0)) throw std::invalid_argument("GaitClock: stride periods must be > 0");
  }
  state_.period_s = schedule_.period(0);
  state_.phase = start_phase;
  state_.time_in_stride_s = start_phase * state_.period_s;
}

int GaitClock::advance(double dt_s) {
  kahan_add(state_.time_s, time_comp_, dt_s);
  kahan_add(state_.time_in_stride_s, in_stride_comp_, dt_s);
  int strikes = 0;
  const double tol = 1e-6 * dt_s;
  while (state_.time_in_stride_s >= state_.period_s - tol) {
    kahan_add(state_.time_in_stride_s, in_stride_comp_, -state_.period_s);
    if (state_.time_in_stride_s < 0.0) {  // landed within tolerance of the boundary
      state_.time_in_stride_s = 0.0;
      in_stride_comp_ = 0.0;
    }
    ++state_.stride_index;
    ++strikes;
    state_.period_s = schedule_.period(state_.stride_index);
  }
  state_.phase = state_.time_in_stride_s / state_.period_s;
  return strikes;
}

}  // namespace talus::gait
