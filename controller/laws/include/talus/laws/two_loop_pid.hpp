#pragma once
// Two-loop PID with two feed-forward loops, thesis Sec. 4.4 (eq. 4.26, Fig. 4.4) as simulated in
// Appendix C lines 23-28 and 197-206.
//
// Outer loop (virtual input a3*z_t, eq. 4.26), x = [e1, de1]:
//   v1  = a3 z_ref + g + z_ref'' + K x - K_I * eI1                         (line 199-200)
//   e2  = a3 z_t - v1,  de2 = a3 z_t' - a3 z_ref' - z_ref''' - K((A+BK)x - B K_I eI1) + K_I e1
// Inner loop (force):
//   F = c_F * ( a3(k/m1 (z_t - z_h) + g + z_ref'') + z_ref'''' + s_K * K[(A+BK)((A+BK)x - B K_I eI1)
//               - B K_I e1] - K_I de1 + K2 [e2, de2] - K_I2 * eI2 )       (line 204-206)
// with A = [0 1; -a3 0], B = [0 1]', K = -place(A, B, {-201.2, -201.1}),
// K2 = -place([0 1; 0 0], B, {-1200.2, -1200.1}), K_I = 284800, K_I2 = 282400.
//
// Deviations / readings of the printed code (docs/controllers.md, "Two-loop PID"):
//  * K, K2 carry the minus sign of Appendix B (Fig. B.5, `K_p=-place(...)`); with the printed
//    Appendix C `place(...)` the outer loop is unstable. Line 204 misses one '(' (unbalanced);
//    restored as K[(A+BK)((A+BK)x - ...) - B K_I e1], the only balanced reading.
//  * "Integral" terms: the code uses eI = e + de*dt, i.e. the error one step ahead, a
//    proportional action -- not an integral. Table 7.1 was produced with it, so it is kept
//    (IntegralSource::kAppendixC). IntegralSource::kIntegrator uses a real integral of e1/e2
//    instead (the text's intent), with anti-windup; with the thesis K_I it is ~8x softer.
//  * PidForm::kAppendixC keeps the printed c_F = 1/a3*a1 (MATLAB precedence: a1/a3 = 1/(m1 a3)),
//    s_K = -1 and differentiates every K_I term as an integral (d/dt -> K_I e1). PidForm::kConsistent
//    uses c_F = m1/a3 (= 1/(a3 a1)), s_K = +1 (d^2 v1/dt^2 enters with +K) and differentiates the
//    one-step-ahead term as the proportional term it is (K_I de1, K_I dde1).
//  * Optional extra integrators (ki_extra_*) with conditional-integration anti-windup; 0 in the thesis.
#include <array>

#include "talus/laws/sea_law.hpp"

namespace talus::laws {

enum class PidForm { kAppendixC, kConsistent };
enum class IntegralSource { kAppendixC, kIntegrator };

struct TwoLoopPidParams {
  SeaModel model{};
  // Appendix C line 25-26 (poles of A+BK and of the inner double integrator), line 27-28.
  std::array<double, 2> outer_poles_radps{-201.2, -201.1};
  // Alternative to the outer poles (used when outer_damping_ratio > 0): roots of
  // s^2 + 2 zeta wn s + wn^2, K = [a3 - wn^2, -2 zeta wn]; wn = 0 means sqrt(k/m2) (K1 = 0), which
  // leaves the heel-on-spring mode's stiffness alone (see talus_adaptive's x_damping_ratio).
  double outer_damping_ratio = 0.0;
  double outer_natural_frequency_radps = 0.0;
  std::array<double, 2> inner_poles_radps{-1200.2, -1200.1};
  double k_i_outer = 284800.0;  // K_I  [1/s^2 per m] acting on eI1
  double k_i_inner = 282400.0;  // K_I2 [1/s^2] acting on eI2
  PidForm form = PidForm::kAppendixC;
  IntegralSource integral = IntegralSource::kAppendixC;
  // Genuine integrators added to v1 / the inner loop (not in the thesis; 0 disables).
  double ki_extra_outer = 0.0;  // [1/s^3]: v1 -= ki_extra_outer * int(e1)
  double ki_extra_inner = 0.0;  // [1/s]:   inner -= ki_extra_inner * int(e2)
  // Integrator clamps (anti-windup backstop), in the integrators' own units.
  double int_e1_limit_ms = 0.05;  // |int e1 dt| <= 50 mm*s
  double int_e2_limit = 500.0;    // |int e2 dt| [m/s]
  // Bumpless start: the integrators are held for this long after reset() (an arming). The start
  // transient (the current ramping in, the heel caught wherever it was) is not the steady error
  // the integrators are for; integrated, it leaves a slow mode that outlasts the stride armed in.
  double integrator_start_hold_s = 0.0;  // 0 = integrate from the first tick (thesis)
};

// Gains from the poles (pole placement of the 2x2 companion forms, as MATLAB place()).
struct TwoLoopPidGains {
  double k1 = 0.0, k2 = 0.0;        // K = [k1 k2]: A+BK has the outer poles
  double kp2_1 = 0.0, kp2_2 = 0.0;  // K2
  double a1 = 0.0;                  // 1/m1 (Appendix C a_1_PID)
  double a2 = 0.0;                  // k/m1 (a_2_PID)
  double a3 = 0.0;                  // k/m2
  double c_force = 0.0;             // prefactor c_F
  double s_k = -1.0;
};
TwoLoopPidGains design_two_loop_pid(const TwoLoopPidParams& p);

struct TwoLoopPidState {
  double int_e1_ms = 0.0;      // integral of e1 [m s]
  double int_e2 = 0.0;         // integral of e2 [m/s]
  bool frozen = false;         // last step held the integrators (anti-windup active)
  double since_reset_s = 0.0;  // [s] since reset(): integrator_start_hold_s counts from here
};

// One control tick. noexcept, allocation-free.
SeaLawOutput two_loop_pid_step(const TwoLoopPidParams& p, const TwoLoopPidGains& g, TwoLoopPidState& s,
                               const SeaLawInput& in) noexcept;

// Convenience bundle (design at construction, step per tick).
class TwoLoopPid {
 public:
  explicit TwoLoopPid(const TwoLoopPidParams& p = {}) : p_(p), g_(design_two_loop_pid(p)) {}
  SeaLawOutput step(const SeaLawInput& in) noexcept { return two_loop_pid_step(p_, g_, s_, in); }
  void reset() { s_ = {}; }
  const TwoLoopPidParams& params() const { return p_; }
  const TwoLoopPidGains& gains() const { return g_; }
  const TwoLoopPidState& state() const { return s_; }

 private:
  TwoLoopPidParams p_;
  TwoLoopPidGains g_;
  TwoLoopPidState s_;
};

}  // namespace talus::laws
