#pragma once
// Adaptive backstepping force law for the series-elastic orthosis, thesis section 4.3
// (eq. 4.13-4.25) with the disturbance observer of section 4.2, re-derived from the
// Lyapunov function eq. 4.19 (see docs/controllers-adaptive.md for every deviation from
// the printed eq. 4.20-4.25 and Appendix C).
//
// Error coordinates (as in the thesis):
//   x   = [z_h - r, dz_h - dr]                                          (4.13-4.15)
//   e_2 = a_3 z_t - alpha_1,  alpha_1 = g + a_3 r + r'' - th^T zeta + K x  (4.16-4.17)
//   e_3 = a_3 dz_t - alpha_2                                            (4.20)
// Update law (4.22): dth/dt = Gamma tau_3, tau_3 = (x^T P B + e_2 beta - mu e_3) zeta.
// With this law V = 1/2 (x^T P x + e_2^2 + e_3^2 + th~^T Gamma^-1 th~ + eps delta^T P_d delta)
// satisfies dV/dt <= -|x|^2 q/2 - c_2 e_2^2 - c_3 e_3^2 (+ decaying delta terms).
//
// step() is allocation-free (fixed-capacity Eigen storage, kMaxQ = 3).
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "talus/adaptive/disturbance_observer.hpp"
#include "talus/adaptive/observer_design.hpp"
#include "talus/adaptive/reference_blend.hpp"
#include "talus/adaptive/types.hpp"

namespace talus::adaptive {

struct BacksteppingGains {
  // Eigenvalues of A + B K (K placed so that A + B K is Hurwitz, as eq. 4.16 requires).
  // Appendix C line 18 places [-850.9, -850.5], but for A - B K, then uses A + B K (unstable).
  std::array<double, 2> x_poles_radps{-850.9, -850.5};
  // Alternative to x_poles_radps (used when x_damping_ratio > 0): eig(A + B K) are the roots of
  // s^2 + 2 zeta wn s + wn^2, i.e. K = [a3 - wn^2, -2 zeta wn]; zeta < 1 gives a complex pair.
  // wn = 0 means the model's heel-on-spring frequency sqrt(k/m2) (K1 = 0): the law then leaves the
  // heel oscillator's stiffness alone and only damps it. That is the design for a transmission much
  // heavier than the heel (realistic plant, ~168 kg reflected at the nut), where real poles would
  // make the nut cancel the 36 Hz heel mode (docs/controllers.md, "Realistic plant at 1 kHz").
  double x_damping_ratio = 0.0;
  double x_natural_frequency_radps = 0.0;
  double lyapunov_q = 2.0;  // (A+BK)^T P + P (A+BK) = -q I  (Appendix C line 19: 2*eye(2))
  double ke2 = 1800.0;      // K_e2, Appendix C line 20
  double ke3 = 3800.0;      // K_e3, Appendix C line 21
  // Adaptation gain Gamma = diag(gamma_diag) if given, else gamma * I.
  // Appendix C line 82-83: gamma_theta = gamma_d = 1e-11 (companion coordinates). 0 = adaptation off.
  double gamma = 1e-11;
  std::vector<double> gamma_diag;
  // Nonlinear damping against the observer transient theta^T delta (Young's inequality in the
  // Lyapunov argument; the thesis' e_2 theta^T theta and Phi terms play this role). Relative to the
  // nominal gains: kappa_2 beta^2 = rho_2 K_e2 and kappa_3 mu^2 = rho_3 K_e3 at theta_hat = 0.
  double rho2 = 0.0;
  double rho3 = 0.0;
  // Robust adaptation (not in the thesis; docs/controllers-adaptive.md, "Robust adaptation"):
  // * Projection of theta_hat onto the box |theta_hat_i - theta_hat(0)_i| <= w_i, w_i =
  //   theta_bound_relative * max(|theta_nominal_i|, |theta_hat(0)_i|, 1e-3 |theta_nominal|_inf)
  //   (theta_nominal: theta of a 1 s stride, the components' own scale). The discrete update is
  //   theta_hat+ = clamp(theta_hat + dt Gamma tau_3): for a diagonal Gamma that is the projection in
  //   the Gamma^-1 norm of V's term theta~^T Gamma^-1 theta~ (eq. 4.19), so it never increases that
  //   term when theta lies in the box, and theta_hat stays bounded whatever the excitation.
  //   0 = no projection (thesis eq. 4.22).
  double theta_bound_relative = 0.0;
  // Anti-windup: hold theta_hat while the actuator saturated on the previous tick (the applied force
  // is not the law's F, so the gradient would learn the saturation as a disturbance).
  bool freeze_on_saturation = false;
};

// Phase-indexed disturbance model (issue 18; not in the thesis; docs/controllers-adaptive.md,
// "Phase-harmonic disturbance model"). On a walking subject the exogenous heel force (the ground
// reaction while the heel is loaded and the wearer's pull towards their own gait, K(phi)(z_u - r))
// repeats with the stride phase phi, with more harmonics and faster transients (heel strike,
// push-off) than the q <= 3 sinusoids of Assumption 2 that the observer's ~20 rad/s poles follow.
// It is linear in parameters with the regressor h(phi) = [1, cos 2 pi j phi, sin 2 pi j phi]:
// a_4 d = psi^T h(phi) + a_4 d_rest. The law takes f = psi_hat^T h(phi) as a known force in
// eq. 4.2 (alpha_1 cancels it, its phase derivatives df/dt = psi_hat^T h' / T, d^2f/dt^2 =
// psi_hat^T h'' / T^2 enter alpha_2 and u), and the observer (eq. 4.10) is given it as known, so
// theta_hat^T zeta estimates only the rest. psi_hat is held through a stride (within it the
// law is the nominal one with a known input: V of eq. 4.19 decreases as in the proof) and updated
// at each new stride by what the observer saw: its estimate's Fourier coefficients over the
// stride, each divided by the observer's own transfer function H(j w_j) = theta_hat^T (j w_j I -
// G)^-1 l at w_j = 2 pi j / T (which undoes its lag), times learning_rate; then projected onto
// |psi_hat_i| <= bound_mps2.
inline constexpr int kMaxPhaseHarmonics = 16;
struct PhaseDisturbanceModel {
  int harmonics = 0;              // J (0 = off: the thesis law)
  double learning_rate = 0.5;     // of the per-stride correction, (0, 1]
  double bound_mps2 = 2.0e4;      // projection box of each coefficient [m/s^2] (a_4 d units)
  double min_stride_phase = 0.8;  // a stride whose phase advanced less than this is not learned from
  // Anti-windup: a stride on which the actuator saturated on more than this fraction of its ticks is
  // not learned from (the feed-forward learned there could not be applied; 1 = learn from every stride).
  double max_saturated_fraction = 1.0;
  // psi_hat(0) = psi_hat after reset() ([c0, cos_1, sin_1, ...], 2J + 1 entries; empty = 0): a prior, e.g. the
  // model of a previous session (tests use it to check the law with a known f against eq. 4.19).
  std::vector<double> psi0;
  double forgetting = 0.0;  // sigma: psi_hat <- (1 - sigma) psi_hat + learning_rate D per stride (leakage)
  // Strike-locked phase (false: the phase passed in, a wrap = a new stride). The reference's phase
  // runs on the last stride's period and wraps at 1 before the strike of a longer stride, so there
  // the loading-response part of the model is applied in late swing, before the heel is down, and
  // learned from there. With strike_phase (and GaitPhase::strikes given) the model's phase is the
  // time since the detected strike over the law's own stride period T_bar (T_bar <- T_bar +
  // period_smoothing (T - T_bar) at each strike, T the reference's new period: with independent
  // strides the mean predicts the next one better than the last one does); past phase 1 the model
  // is held at its phase-1 value (df/dt = 0) until the strike, and a stride is learned from strike
  // to strike. The phase starts at the reference's phase of the strike (GaitPhase::phase_at_strike) and
  // holds past 1 + that.
  bool strike_phase = false;
  double period_smoothing = 1.0;  // (0, 1]; 1 = the reference's period (the last stride)
  // A stride after which the reference's phase at the strike (its learned phase at detection) moved
  // by more than this is not learned from: it ran on a phase that was off by that much, and what
  // it taught would sit that far from the events it came from (1 = learn regardless).
  double max_phase_at_strike_change = 1.0;
};

// The stride phase the reference runs on (the phase model's phi): phase in [0, 1), period > 0.
// period_s = 0: unknown (the phase model is not applied on that tick).
struct GaitPhase {
  double phase = 0.0;
  double period_s = 0.0;
  std::int64_t strikes = -1;  // heel strikes the reference has counted (-1 = not given)
  // The phase the reference gives the detected strike (its phase at detection, learned or
  // configured): a stride runs from it to 1 + it, so the strike-locked phase holds only past that.
  double phase_at_strike = 0.0;
  // The weight of the phase model's prior psi0 (PhaseDisturbanceModel::psi0) in f, with its first two
  // time derivatives: f = (psi_hat - (1 - w) psi0)^T h(phi), so w = 1 is the model as learned from
  // psi0 and w = 0 leaves only what was learned beyond it. The stride plan's heel force is such a
  // prior, true only on the plan's stride: SeaDeviceLaw fades it in and out with the plan.
  double prior_weight = 1.0, prior_weight_rate = 0.0, prior_weight_acc = 0.0;  // [1], [1/s], [1/s^2]
};

struct AdaptiveLawParams {
  PlantModel plant;
  PhaseDisturbanceModel phase_model;
  ObserverDesignParams observer;
  BacksteppingGains gains;
  double dt_s = 1.0e-5;  // control period (Appendix C line 87 uses 1e-5)
  // Start-up blend time from the measured state to the reference (0 = off, thesis behaviour).
  double blend_time_s = 0.2;
  // theta_hat(0) (empty = 0 as in Appendix C line 77). theta_prior_omegas_radps non-empty
  // (q entries) sets theta_hat(0) = theta for those frequencies instead (an offline prior);
  // theta_prior_period_s > 0 does so for the stride harmonics 2 pi k / T, k = 1..q, so d_hat =
  // theta^T zeta is a disturbance observer from the first tick, without waiting for adaptation.
  std::vector<double> theta0;
  std::vector<double> theta_prior_omegas_radps;
  double theta_prior_period_s = 0.0;
  // Observer output zeta(0) (empty = 0). With zeta(0) = tau(0) = M w(0) the observer error delta
  // is zero from the start (used by the Lyapunov-decrease test; a warm start in general).
  std::vector<double> zeta0;
  // Faults (latched until reset(); output force is 0 while faulted).
  double force_fault_n = 2.0e4;     // |F| above this: the law asks for something no actuator gives
  double d_hat_fault_n = 1.0e5;     // |theta_hat^T zeta / a_4| above this: estimator blow-up
  double theta_fault_factor = 1e6;  // |theta_hat|_inf > factor * max(1, |theta_nominal|_inf): blow-up
};

enum class AdaptiveFault : std::uint8_t {
  None = 0,
  NonFiniteInput,   // measurement or reference NaN/Inf
  NonFiniteState,   // force, estimate or observer state NaN/Inf
  EstimateBlowUp,   // theta_hat or d_hat beyond the configured bound
  ForceOutOfRange,  // |F| > force_fault_n
};
const char* to_string(AdaptiveFault f);

struct AdaptiveLawOutput {
  double force_n = 0.0;  // actuator force F (eq. 4.21), 0 when faulted
  bool fault = false;
  AdaptiveFault reason = AdaptiveFault::None;
  double d_hat_n = 0.0;  // disturbance estimate theta_hat^T zeta / a_4 (compare with d in eq. 4.2)
  double e1_m = 0.0;     // z_h - r_blended
  double e1dot_mps = 0.0;
  double e2 = 0.0;     // eq. 4.17 [m/s^2]
  double e3 = 0.0;     // eq. 4.20 [m/s^3]
  double blend = 1.0;  // start-up blend weight s (1 = tracking the true reference)
};

class AdaptiveBacksteppingLaw {
 public:
  // Design (pole placement, Lyapunov, observer pair, ZOH discretisation). May allocate, may throw
  // std::invalid_argument for an invalid configuration.
  explicit AdaptiveBacksteppingLaw(const AdaptiveLawParams& p);

  // Clear estimates and faults; the next step() captures the start state and blends in again.
  // A disturbance observer that has been following the plant (observe()) keeps its state: the
  // start then uses the disturbance as it is, not "no disturbance". What is learned over strides is
  // kept too, as the learned phase at detection is: theta_hat and the phase model psi_hat, unless the
  // law faulted since or they are not finite (then theta_hat(0) and psi0). A theta_hat carried over
  // is held through the arming transient (see step()). `applied_force_n`: the force
  // F of eq. 4.1 the actuator applies now (0 for an unpowered one, in the law's own terms); the
  // start trajectory continues the motion that force gives, so the first command is that force.
  void reset(double applied_force_n = 0.0);
  // While the law is not driving (disarmed): only the disturbance observer (eq. 4.9-4.10, which
  // needs no force) follows the measurements, so that at arming d_hat already balances the
  // loads on the heel and the start-up blend begins from the heel's true acceleration and jerk
  // instead of demanding tens of kN to "stop" an acceleration that is not there. Allocation-free.
  void observe(const SeaMeasurement& m);
  // One control period. Allocation-free. `ref` is the raw heel reference at this tick.
  // `actuator_saturated`: the actuator clipped the previous command (anti-windup of theta_hat).
  // `phase`: the stride phase of `ref` (the phase model's phi; ignored without one).
  AdaptiveLawOutput step(const SeaMeasurement& m, const HeelReference& ref, bool actuator_saturated = false,
                         const GaitPhase& phase = {});

  // Design results (for tests, logs and docs).
  const Eigen::RowVector2d& K() const { return K_; }
  const Eigen::Matrix2d& P() const { return P_; }
  const Eigen::Matrix2d& Ac() const { return Ac_; }  // A + B K
  const ObserverPair& observer_pair() const { return pair_; }
  const VecN& theta_hat() const { return th_; }
  const VecN& zeta() const { return zeta_; }
  const VecN& theta_nominal() const { return th_nom_; }  // theta for w = 2 pi k rad/s (1 s stride)
  // The projection box (lo = hi = +-inf without projection).
  const VecN& theta_lower() const { return th_lo_; }
  const VecN& theta_upper() const { return th_hi_; }
  // Ticks on which the update was held (saturation, the arming transient) or clipped by the projection.
  std::uint64_t adaptation_frozen_ticks() const { return frozen_ticks_; }
  std::uint64_t adaptation_projected_ticks() const { return projected_ticks_; }
  // Phase-indexed disturbance model: coefficients psi_hat [c0, cos_1, sin_1, ...] (2J + 1), strides learned.
  const double* phase_model() const { return psi_.data(); }
  std::uint64_t phase_model_updates() const { return phase_model_updates_; }
  double kappa2() const { return kappa2_; }
  double kappa3() const { return kappa3_; }
  const AdaptiveLawParams& params() const { return p_; }
  bool faulted() const { return fault_ != AdaptiveFault::None; }
  AdaptiveFault fault_reason() const { return fault_; }
  std::uint64_t ticks() const { return tick_; }

 private:
  AdaptiveLawOutput faulted_output(AdaptiveFault why);
  void forget_phase_model();  // psi_hat = psi0

  AdaptiveLawParams p_;
  ObserverPair pair_;
  DisturbanceObserver obs_;
  ReferenceBlend blend_;
  Eigen::RowVector2d K_;
  Eigen::Matrix2d A_, Ac_, P_;
  // Phase-indexed disturbance model: psi_hat, the stride's accumulated sum of
  // theta_hat^T zeta h(phi) dphi, the phase advanced, the previous phase.
  void learn_phase_model(double period_s);
  std::array<double, 2 * kMaxPhaseHarmonics + 1> psi_{}, acc_{};
  // Strike-locked phase: strikes counted at the last step, strikes seen since reset(), time since the
  // strike, the law's stride period T_bar.
  std::int64_t last_strikes_ = -1, strikes_seen_ = 0;
  double last_phase_at_strike_ = 0.0;
  double since_strike_s_ = 0.0, stride_period_s_ = 0.0;
  double acc_dphi_ = 0.0, last_phase_ = -1.0;
  std::uint64_t acc_ticks_ = 0, acc_saturated_ = 0;
  bool acc_valid_ = false;
  std::uint64_t phase_model_updates_ = 0;
  VecN gamma_, th0_, zeta0_, th_, th_nom_, zeta_, Gz_, Xi_, tau3_, thdot_, dA2_, th_lo_, th_hi_, th_next_;
  std::uint64_t frozen_ticks_ = 0, projected_ticks_ = 0;
  double kappa2_ = 0.0, kappa3_ = 0.0, theta_fault_abs_ = 0.0;
  std::uint64_t tick_ = 0;
  bool started_ = false;
  bool observing_ = false;       // obs_ follows the plant (observe() since the last fault)
  bool hold_transient_ = false;  // theta_hat carried over at the last reset(): held through the arming transient
  double start_force_n_ = 0.0;
  AdaptiveFault fault_ = AdaptiveFault::None;
};

// The prior frequencies theta_hat(0) is set for: theta_prior_omegas_radps, else the q stride
// harmonics 2 pi k / theta_prior_period_s, else none.
std::vector<double> theta_prior_frequencies(const AdaptiveLawParams& p);

// Appendix C gains and the thesis observer for q. q = 1: exactly the App. C pair (companion form),
// gamma = 1e-11. q = 2: companion form with default_observer_poles(2) (the printed q = 2 pair is
// not Hurwitz), gamma = 1e-11. q = 3: modal form, gamma = 0 (see the .cpp). blend_time_s = 0
// reproduces the thesis start (all states 0, which with these gains asks for tens of kN).
AdaptiveLawParams thesis_params(int q);

// Gains from the adaptation study (docs/controllers-adaptive.md): modal pair, A+BK poles at
// -400 rad/s, K_e2 = 850, K_e3 = 1800, gamma = 1e-11, 0.1 s start-up blend. Against the App. C
// gains without working adaptation: ~10x smaller tracking error at half the feedback bandwidth,
// same peak force (set by the disturbance itself), and d_hat tracks d.
AdaptiveLawParams recommended_params(int q);

// theta_hat + dt * thdot clipped to [lo, hi] componentwise (the projection of the update law). Writes
// the result to `out` and returns true when a component was clipped. Allocation-free.
bool project_update(const VecN& theta_hat, const VecN& thdot, double dt_s, const VecN& lo, const VecN& hi, VecN& out);

// A Fourier series v(phi) = c0 + sum_j (c_{2j-1} cos 2 pi j phi + c_{2j} sin 2 pi j phi) and its first and
// second derivatives in phi, j = 1..harmonics. Allocation-free (cos/sin by recurrence).
struct PhaseSeriesValue {
  double v = 0.0, dv = 0.0, d2v = 0.0;
};
PhaseSeriesValue phase_series(const double* c, int harmonics, double phase);

// Two-by-two helpers used at design time (exposed for tests).
// K with eig(A + B K) = poles for A = [0 1; -a3 0], B = [0 1]^T.
Eigen::RowVector2d place_for_a_plus_bk(double a3, const std::array<double, 2>& poles);
// K with eig(A + B K) = roots of s^2 + 2 zeta wn s + wn^2 (zeta > 0, wn > 0; complex for zeta < 1).
Eigen::RowVector2d place_for_a_plus_bk_damped(double a3, double wn_radps, double zeta);
// Solve Ac^T P + P Ac = -Q.
Eigen::Matrix2d lyapunov2(const Eigen::Matrix2d& Ac, const Eigen::Matrix2d& Q);

}  // namespace talus::adaptive
