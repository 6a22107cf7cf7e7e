#pragma once
// Start-up blend: the law tracks r_b(t) = (1 - s) r_s(t) + s r(t), s = smoothstep9(t / T).
// r_s(t) = z0 + E(t / tau) (v0 t + a0 t^2/2 + j0 t^3/6 + s0 t^4/24) with E(y) = e^-y sum_{k<=4} y^k/k!:
// it has the measured heel position and velocity and the model's acceleration, jerk and snap at t = 0
// (E - 1 has zero derivatives up to 4th order at 0), so the backstepping errors x, e_2, e_3 are
// all zero at the first tick and the first force is the model-consistent one (no start-up
// spike); and it settles within ~10 tau instead of running away like a plain Taylor cubic (the
// thesis start, all states 0 and F = 0, is a free fall). s has zero derivatives up to 4th order
// at both ends, so r_b is C^4 (the law needs d^4 r/dt^4). For t >= T, r_b = r.
#include "talus/adaptive/types.hpp"

namespace talus::adaptive {

struct StartState {
  double z_m = 0.0, v_mps = 0.0, a_mps2 = 0.0, j_mps3 = 0.0, s_mps4 = 0.0;  // heel position .. snap
};

// s(tau) = 126 tau^5 - 420 tau^6 + 540 tau^7 - 315 tau^8 + 70 tau^9 and d^k s/dtau^k, k = 0..4,
// clamped (s = 1, derivatives 0) outside [0, 1].
void smoothstep9(double tau, double out[5]);

class ReferenceBlend {
 public:
  // settle_time_s = tau of E (default T/40, e.g. 5 ms for T = 0.2 s).
  void start(const StartState& s0, double blend_time_s, double settle_time_s = -1.0) {
    s0_ = s0;
    T_ = blend_time_s;
    tau_ = settle_time_s > 0.0 ? settle_time_s : T_ / 40.0;
  }
  // t_s: time since start. Allocation-free.
  HeelReference apply(const HeelReference& target, double t_s) const;
  double weight(double t_s) const;  // s(t / T), 1 when blending is off
  double blend_time_s() const { return T_; }

 private:
  StartState s0_{};
  double T_ = 0.0;
  double tau_ = 0.0;
};

}  // namespace talus::adaptive
