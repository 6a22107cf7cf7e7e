#pragma once
// A stride plan for the heel (issue 18 item 3): the reference reshaped by a periodic offset in
// the gait phase, r_p(t) = r(t) + delta(phi(t)), delta(phi) = c0 + sum_j (a_j cos 2 pi j phi +
// b_j sin 2 pi j phi). The offset is what the actuator's best stride (the tracking floor,
// talus_sim_core, planned on a share of the current and back-EMF limits) does differently from
// the reference: it moves early where the reference asks more speed or force than the nut has.
// The law then tracks a heel trajectory the actuator can follow, with room left for feedback.
// delta is made offline (talus-sim --write-plan) for a subject and a stride period; a Fourier
// series in phi so that r_p stays 4 times differentiable (the backstepping law needs d4r/dt4):
// d^k delta/dt^k = delta^(k)(phi) / T^k on a stride of period T. Fixed capacity, allocation-free.
#include "talus/laws/sea_law.hpp"

namespace talus::laws {

inline constexpr int kMaxPlanHarmonics = 64;

struct StridePlan {
  bool enabled = false;
  int harmonics = 0;                                 // J
  double coefficients[2 * kMaxPlanHarmonics + 1]{};  // [c0, a_1, b_1, ..., a_J, b_J] [m]
  double period_s = 0.0;  // the stride period it was planned for (reported; scaling is by phi)
};

// delta and its first four time derivatives on a stride of period_s at phase phi (any real phi,
// the series is periodic). period_s <= 0: zero (no phase known yet).
HeelReference stride_plan_offset(const StridePlan& p, double phase, double period_s) noexcept;

// The reference plus the plan's offset (r unchanged when the plan is disabled).
HeelReference apply_stride_plan(const StridePlan& p, const HeelReference& r, double phase, double period_s) noexcept;

// Least-squares Fourier coefficients of samples v[i] at phase i / n, i = 0..n-1 (a uniform grid
// over one stride), J harmonics (J < n / 2). Writes p.coefficients and p.harmonics; false when
// the arguments do not allow it (n too small, J out of range, a non-finite sample).
bool fit_stride_plan(StridePlan& p, const double* v, int n, int harmonics) noexcept;

}  // namespace talus::laws
