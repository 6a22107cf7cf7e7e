#include "talus/adaptive/backstepping_law.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>

namespace talus::adaptive {

const char* to_string(AdaptiveFault f) {
  switch (f) {
    case AdaptiveFault::None:
      return "none";
    case AdaptiveFault::NonFiniteInput:
      return "non-finite measurement or reference";
    case AdaptiveFault::NonFiniteState:
      return "non-finite force, estimate or observer state";
    case AdaptiveFault::EstimateBlowUp:
      return "disturbance estimate blew up";
    case AdaptiveFault::ForceOutOfRange:
      return "force command beyond fault limit";
  }
  return "unknown";
}

Eigen::RowVector2d place_for_a_plus_bk(double a3, const std::array<double, 2>& p) {
  // A + B K = [0 1; K1 - a3, K2]: char. poly s^2 - K2 s + (a3 - K1) = (s - p1)(s - p2).
  if (!(p[0] < 0.0 && p[1] < 0.0)) throw std::invalid_argument("x_poles must be negative (A+BK Hurwitz)");
  return Eigen::RowVector2d(a3 - p[0] * p[1], p[0] + p[1]);
}

Eigen::RowVector2d place_for_a_plus_bk_damped(double a3, double wn, double zeta) {
  // s^2 - K2 s + (a3 - K1) = s^2 + 2 zeta wn s + wn^2.
  if (!(wn > 0.0 && zeta > 0.0)) throw std::invalid_argument("x natural frequency and damping ratio must be > 0");
  return Eigen::RowVector2d(a3 - wn * wn, -2.0 * zeta * wn);
}

Eigen::Matrix2d lyapunov2(const Eigen::Matrix2d& Ac, const Eigen::Matrix2d& Q) {
  // vec(Ac^T P + P Ac) = (I kron Ac^T + Ac^T kron I) vec(P)
  Eigen::Matrix4d L = Eigen::Matrix4d::Zero();
  const Eigen::Matrix2d At = Ac.transpose();
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      L.block<2, 2>(2 * i, 2 * j) += At(i, j) * Eigen::Matrix2d::Identity();
      if (i == j) L.block<2, 2>(2 * i, 2 * j) += At;
    }
  const Eigen::Vector4d q(Q(0, 0), Q(1, 0), Q(0, 1), Q(1, 1));
  const Eigen::Vector4d v = L.fullPivLu().solve(-q);
  Eigen::Matrix2d P;
  P << v(0), v(2), v(1), v(3);
  return 0.5 * (P + P.transpose());
}

AdaptiveLawParams thesis_params(int q) {
  AdaptiveLawParams p;
  p.observer.q = q;
  p.observer.poles_radps = default_observer_poles(q);
  p.gains = BacksteppingGains{};  // Appendix C values are the defaults
  p.blend_time_s = 0.0;
  if (q <= 2) {
    p.observer.form = ObserverForm::Companion;
  } else {
    // No thesis design for q = 3, and the companion form is numerically unusable at n = 7
    // (coefficients ~1e16). gamma = 1e-11 in companion coordinates means "no adaptation"
    // (see docs), so the equivalent here is the modal pair with gamma = 0.
    p.observer.form = ObserverForm::Modal;
    p.gains.gamma = 0.0;
  }
  return p;
}

std::vector<double> theta_prior_frequencies(const AdaptiveLawParams& p) {
  if (!p.theta_prior_omegas_radps.empty() || !(p.theta_prior_period_s > 0.0)) return p.theta_prior_omegas_radps;
  std::vector<double> w;
  for (int k = 1; k <= p.observer.q; ++k) w.push_back(2.0 * M_PI * k / p.theta_prior_period_s);
  return w;
}

AdaptiveLawParams recommended_params(int q) {
  AdaptiveLawParams p;
  p.observer.q = q;
  p.observer.form = ObserverForm::Modal;
  p.gains.x_poles_radps = {-400.2, -399.8};
  p.gains.ke2 = 850.0;
  p.gains.ke3 = 1800.0;
  p.gains.gamma = 1e-11;
  p.blend_time_s = 0.1;
  return p;
}

namespace {
// visit(j, cos 2 pi j phi, sin 2 pi j phi) for j = 1..harmonics, by the angle-sum recurrence
// (one cos and one sin per call, nothing allocated).
template <class Visit>
void for_each_harmonic(double phase, int harmonics, Visit&& visit) {
  const double c1 = std::cos(2.0 * M_PI * phase), s1 = std::sin(2.0 * M_PI * phase);
  double cj = 1.0, sj = 0.0;
  for (int j = 1; j <= harmonics; ++j) {
    const double cn = cj * c1 - sj * s1, sn = sj * c1 + cj * s1;
    cj = cn;
    sj = sn;
    visit(j, cj, sj);
  }
}
}  // namespace

PhaseSeriesValue phase_series(const double* c, int harmonics, double phase) {
  PhaseSeriesValue o;
  o.v = c[0];
  for_each_harmonic(phase, harmonics, [&](int j, double cj, double sj) {
    const double a = c[2 * j - 1], b = c[2 * j], wj = 2.0 * M_PI * j;
    o.v += a * cj + b * sj;
    o.dv += wj * (-a * sj + b * cj);
    o.d2v -= wj * wj * (a * cj + b * sj);
  });
  return o;
}

AdaptiveBacksteppingLaw::AdaptiveBacksteppingLaw(const AdaptiveLawParams& p)
    : p_(p), pair_(design_observer(p.observer)), obs_(pair_, p.plant, p.dt_s) {
  const int n = pair_.n;
  const PhaseDisturbanceModel& pm = p.phase_model;
  if (pm.harmonics < 0 || pm.harmonics > kMaxPhaseHarmonics)
    throw std::invalid_argument("phase model: harmonics must be in 0..16");
  if (pm.harmonics > 0 && !(pm.learning_rate > 0.0 && pm.learning_rate <= 1.0 && pm.bound_mps2 > 0.0 &&
                            pm.min_stride_phase > 0.0 && pm.min_stride_phase <= 1.0))
    throw std::invalid_argument("phase model: learning_rate and min_stride_phase must be in (0, 1], bound_mps2 > 0");
  if (pm.harmonics > 0 && !(pm.forgetting >= 0.0 && pm.forgetting <= 1.0 && pm.max_saturated_fraction >= 0.0 &&
                            pm.max_saturated_fraction <= 1.0))
    throw std::invalid_argument("phase model: forgetting and max_saturated_fraction must be in [0, 1]");
  if (pm.harmonics > 0 && !(pm.period_smoothing > 0.0 && pm.period_smoothing <= 1.0))
    throw std::invalid_argument("phase model: period_smoothing must be in (0, 1]");
  if (!pm.psi0.empty() && static_cast<int>(pm.psi0.size()) != 2 * pm.harmonics + 1)
    throw std::invalid_argument("phase model: psi0 needs 2 harmonics + 1 entries");
  const double a3 = p.plant.a3();
  A_ << 0.0, 1.0, -a3, 0.0;
  if (p.gains.x_damping_ratio > 0.0) {
    const double wn = p.gains.x_natural_frequency_radps > 0.0 ? p.gains.x_natural_frequency_radps : std::sqrt(a3);
    K_ = place_for_a_plus_bk_damped(a3, wn, p.gains.x_damping_ratio);
  } else {
    K_ = place_for_a_plus_bk(a3, p.gains.x_poles_radps);
  }
  Ac_ = A_ + Eigen::Vector2d(0.0, 1.0) * K_;
  if (!(p.gains.lyapunov_q > 0.0)) throw std::invalid_argument("lyapunov_q must be > 0");
  P_ = lyapunov2(Ac_, p.gains.lyapunov_q * Eigen::Matrix2d::Identity());
  if (!(p.gains.ke2 > 0.0 && p.gains.ke3 > 0.0)) throw std::invalid_argument("K_e2, K_e3 must be > 0");

  gamma_ = VecN::Constant(n, p.gains.gamma);
  if (!p.gains.gamma_diag.empty()) {
    if (static_cast<int>(p.gains.gamma_diag.size()) != n) throw std::invalid_argument("gamma_diag needs 2q+1 entries");
    for (int i = 0; i < n; ++i) gamma_(i) = p.gains.gamma_diag[i];
  }
  if ((gamma_.array() < 0.0).any()) throw std::invalid_argument("adaptation gains must be >= 0");

  th0_ = VecN::Zero(n);
  if (!p.theta0.empty()) {
    if (static_cast<int>(p.theta0.size()) != n) throw std::invalid_argument("theta0 needs 2q+1 entries");
    for (int i = 0; i < n; ++i) th0_(i) = p.theta0[i];
  } else if (const auto prior = theta_prior_frequencies(p); !prior.empty()) {
    th0_ = theta_for_frequencies(pair_, prior);
  }
  std::vector<double> w_nom;
  for (int i = 1; i <= p.observer.q; ++i) w_nom.push_back(2.0 * M_PI * i);
  th_nom_ = theta_for_frequencies(pair_, w_nom);
  theta_fault_abs_ = p.theta_fault_factor * std::max(1.0, th_nom_.cwiseAbs().maxCoeff());
  if (!(p.gains.theta_bound_relative >= 0.0)) throw std::invalid_argument("theta_bound_relative must be >= 0");
  th_lo_ = VecN::Constant(n, -std::numeric_limits<double>::infinity());
  th_hi_ = VecN::Constant(n, std::numeric_limits<double>::infinity());
  if (p.gains.theta_bound_relative > 0.0) {
    const double floor = 1e-3 * th_nom_.cwiseAbs().maxCoeff();
    for (int i = 0; i < n; ++i) {
      const double w = p.gains.theta_bound_relative * std::max({std::abs(th_nom_(i)), std::abs(th0_(i)), floor});
      th_lo_(i) = th0_(i) - w;
      th_hi_(i) = th0_(i) + w;
    }
  }
  th_next_ = VecN::Zero(n);

  // Nonlinear damping weights relative to the nominal (theta_hat = 0, zero error) values of
  // beta = theta_hat^T l - K B and mu = d alpha_2 / d varpi.
  const double K2 = K_(1);
  const double beta0 = -K2;
  kappa2_ = p.gains.rho2 * p.gains.ke2 / (beta0 * beta0);
  const double KWG0 = K_ * (Ac_.col(1) + Eigen::Vector2d(0.0, beta0));
  const double mu0 = KWG0 - P_(1, 1) - p.gains.ke2 * beta0 - kappa2_ * beta0 * beta0 * beta0;
  kappa3_ = p.gains.rho3 * p.gains.ke3 / (mu0 * mu0);

  zeta0_ = VecN::Zero(n);
  if (!p.zeta0.empty()) {
    if (static_cast<int>(p.zeta0.size()) != n) throw std::invalid_argument("zeta0 needs 2q+1 entries");
    for (int i = 0; i < n; ++i) zeta0_(i) = p.zeta0[i];
  }
  zeta_ = VecN::Zero(n);
  Gz_ = VecN::Zero(n);
  Xi_ = VecN::Zero(n);
  tau3_ = VecN::Zero(n);
  thdot_ = VecN::Zero(n);
  dA2_ = VecN::Zero(n);
  th_ = th0_;
  forget_phase_model();
  reset();
}

void AdaptiveBacksteppingLaw::forget_phase_model() {
  psi_.fill(0.0);
  for (std::size_t i = 0; i < p_.phase_model.psi0.size(); ++i) psi_[i] = p_.phase_model.psi0[i];
}

void AdaptiveBacksteppingLaw::reset(double applied_force_n) {
  start_force_n_ = applied_force_n;
  // What is learned over strides (theta_hat, the phase model) is the wearer's: it outlives a disarm,
  // as the learned phase at detection does. Not what was learned up to a fault, or a non-finite one.
  bool psi_finite = true;
  for (double v : psi_) psi_finite = psi_finite && std::isfinite(v);
  const bool keep = fault_ == AdaptiveFault::None;
  if (!keep || !psi_finite) forget_phase_model();
  if (!keep || !th_.allFinite()) th_ = th0_;
  hold_transient_ = started_ && th_ != th0_;  // theta_hat carried over from an earlier arming
  last_strikes_ = -1;
  strikes_seen_ = 0;
  since_strike_s_ = 0.0;
  stride_period_s_ = 0.0;
  acc_.fill(0.0);
  acc_dphi_ = 0.0;
  acc_ticks_ = 0;
  acc_saturated_ = 0;
  last_phase_ = -1.0;
  acc_valid_ = false;
  th_next_ = th_;
  tick_ = 0;
  started_ = false;
  fault_ = AdaptiveFault::None;
  if (!observing_ || !obs_.eta().allFinite()) {
    observing_ = false;
    obs_.reset(0.0, zeta0_);
  }
}

void AdaptiveBacksteppingLaw::observe(const SeaMeasurement& m) {
  if (!std::isfinite(m.x1_m) || !std::isfinite(m.x2_m) || !std::isfinite(m.v2_mps)) {
    observing_ = false;  // start over from the next finite sample
    return;
  }
  if (!observing_) {
    obs_.reset(m.v2_mps, zeta0_);
    observing_ = true;
  }
  obs_.advance(m.v2_mps, m.x1_m - m.x2_m);
  if (!obs_.eta().allFinite()) observing_ = false;
}

AdaptiveLawOutput AdaptiveBacksteppingLaw::faulted_output(AdaptiveFault why) {
  if (fault_ == AdaptiveFault::None) fault_ = why;
  AdaptiveLawOutput o;
  o.force_n = 0.0;
  o.fault = true;
  o.reason = fault_;
  return o;
}

bool project_update(const VecN& th, const VecN& thdot, double dt, const VecN& lo, const VecN& hi, VecN& out) {
  bool clipped = false;
  for (Eigen::Index i = 0; i < th.size(); ++i) {
    const double v = th(i) + dt * thdot(i);
    const double c = std::min(std::max(v, lo(i)), hi(i));
    clipped = clipped || c != v;
    out(i) = c;
  }
  return clipped;
}

void AdaptiveBacksteppingLaw::learn_phase_model(double period_s) {
  // The stride's Fourier coefficients of y = theta_hat^T zeta (acc_ / acc_dphi_: a_0 = mean, a_j, b_j
  // = 2 mean of y cos, y sin), each harmonic divided by the observer's H(j w_j) = theta_hat^T (j w_j I -
  // G)^-1 l: y_j = H d_j for the rest d of a_4 d the observer is driven by (zeta = (sI - G)^-1 l d).
  const PhaseDisturbanceModel& pm = p_.phase_model;
  const int J = pm.harmonics;
  const int n = pair_.n;
  using CMat = Eigen::Matrix<std::complex<double>, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDim, kMaxDim>;
  using CVec = Eigen::Matrix<std::complex<double>, Eigen::Dynamic, 1, 0, kMaxDim, 1>;
  CMat M(n, n);
  CVec lc(n), xs(n);
  for (int i = 0; i < n; ++i) lc(i) = pair_.l(i);
  // Leakage towards the prior psi0 (sigma-modification about a nominal value; psi0 empty: towards 0).
  for (int i = 0; i <= 2 * J; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const double prior = k < pm.psi0.size() ? pm.psi0[k] : 0.0;
    psi_[k] = prior + (1.0 - pm.forgetting) * (psi_[k] - prior);
  }
  for (int j = 0; j <= J; ++j) {
    const double w = 2.0 * M_PI * j / period_s;
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) M(r, c) = std::complex<double>(0.0, r == c ? w : 0.0) - pair_.G(r, c);
    xs = M.partialPivLu().solve(lc);
    std::complex<double> H = 0.0;
    for (int i = 0; i < n; ++i) H += th_(i) * xs(i);
    if (!(std::abs(H) > 1e-3)) continue;  // the observer does not see this harmonic: nothing to learn
    if (j == 0) {
      const double d0 = (acc_[0] / acc_dphi_) / H.real();
      psi_[0] += pm.learning_rate * d0;
      continue;
    }
    const double a = 2.0 * acc_[static_cast<std::size_t>(2 * j - 1)] / acc_dphi_;
    const double b = 2.0 * acc_[static_cast<std::size_t>(2 * j)] / acc_dphi_;
    const std::complex<double> D = std::complex<double>(a, -b) / H;  // y = Re(Y e^{j w t}), Y = a - j b
    psi_[static_cast<std::size_t>(2 * j - 1)] += pm.learning_rate * D.real();
    psi_[static_cast<std::size_t>(2 * j)] += pm.learning_rate * -D.imag();
  }
  for (int i = 0; i <= 2 * J; ++i) {
    auto& v = psi_[static_cast<std::size_t>(i)];
    v = std::min(std::max(v, -pm.bound_mps2), pm.bound_mps2);
  }
  ++phase_model_updates_;
}

AdaptiveLawOutput AdaptiveBacksteppingLaw::step(const SeaMeasurement& m, const HeelReference& ref_in,
                                                bool actuator_saturated, const GaitPhase& phase) {
  if (fault_ != AdaptiveFault::None) return faulted_output(fault_);
  const double z1 = m.x1_m, v1 = m.v1_mps, z2 = m.x2_m, v2 = m.v2_mps;
  if (!std::isfinite(z1) || !std::isfinite(v1) || !std::isfinite(z2) || !std::isfinite(v2) ||
      !std::isfinite(ref_in.z_m) || !std::isfinite(ref_in.dz_mps) || !std::isfinite(ref_in.d2z_mps2) ||
      !std::isfinite(ref_in.d3z_mps3) || !std::isfinite(ref_in.d4z_mps4))
    return faulted_output(AdaptiveFault::NonFiniteInput);

  const PlantModel& pl = p_.plant;
  const double a3 = pl.a3(), g = pl.g_mps2;
  const double ke2 = p_.gains.ke2, ke3 = p_.gains.ke3;
  const double k2 = kappa2_, k3 = kappa3_;
  const MatN& G = pair_.G;
  const VecN& l = pair_.l;

  if (!started_) {
    // The observer starts at zeta0 unless it has been following the plant while disarmed
    // (observe()). The blend starts from the measured heel motion with the model's acceleration
    // (eq. 4.2 with a_4 d = theta_hat^T zeta) and jerk.
    if (!observing_) obs_.reset(v2, zeta0_);
    observing_ = true;
    obs_.zeta(v2, zeta_);
    // Heel acceleration and jerk the law itself predicts (eq. 4.2 with a_4 d = theta_hat^T zeta and
    // d/dt (theta_hat^T zeta) = theta_hat^T Xi), so that e_2 = e_3 = 0 at the first tick.
    Gz_.noalias() = G * zeta_;
    const double s_0 = th_.dot(zeta_);
    StartState s0;
    s0.z_m = z2;
    s0.v_mps = v2;
    s0.a_mps2 = a3 * (z1 - z2) - g + s_0;
    s0.j_mps3 = a3 * (v1 - v2) + th_.dot(Gz_) + th_.dot(l) * s_0;
    // Snap of the motion the applied force gives: a_3 (z_t'' - z_h'') + d^2(theta_hat^T zeta)/dt^2,
    // z_t'' from eq. 4.1 with F = start_force_n_. So u = a_3 z_t'' at the first tick is exactly
    // that: the first force command is the force already applied, whatever the heel and nut do.
    const double nut_acc = -g - pl.a1() * (z1 - z2) + start_force_n_ / pl.m1_kg;
    const VecN xi0 = Gz_ + l * s_0;
    const double h0 = th_.dot(xi0);
    s0.s_mps4 = a3 * (nut_acc - s0.a_mps2) + th_.dot(G * xi0) + th_.dot(l) * h0;
    blend_.start(s0, p_.blend_time_s);
    started_ = true;
  }
  const double t = static_cast<double>(tick_) * p_.dt_s;
  const HeelReference r = blend_.apply(ref_in, t);

  // --- observer, eq. 4.9 ---------------------------------------------------------------------
  obs_.zeta(v2, zeta_);
  const double s = th_.dot(zeta_);  // theta_hat^T zeta = a_4 d_hat
  Gz_.noalias() = G * zeta_;
  Xi_ = Gz_ + l * s;  // Xi = G zeta + l theta_hat^T zeta (below 4.18)
  const double thl = th_.dot(l);

  // --- phase-indexed disturbance model f = psi_hat^T h(phi) (a known force in eq. 4.2 within the
  // stride; PhaseDisturbanceModel): f, df/dt, d^2f/dt^2. A new stride (phase wrapped) first
  // updates psi_hat from the stride before.
  double f = 0.0, fd = 0.0, fdd = 0.0;
  const int Jp = p_.phase_model.harmonics;
  const bool phase_ok = phase.period_s > 0.0 && std::isfinite(phase.phase) && std::isfinite(phase.period_s);
  const PhaseDisturbanceModel& pm = p_.phase_model;
  // Strike-locked phase: nothing before the reference's first strike (it holds, its period is a guess).
  const bool by_strike = pm.strike_phase && phase.strikes >= 0;
  if (Jp > 0 && phase_ok && !(by_strike && phase.strikes == 0)) {
    const double ph = phase.phase - std::floor(phase.phase);
    // The model's phase phi and its rate; by default the phase passed in (a wrap = a new stride).
    double phi = ph, rate = 1.0 / phase.period_s, learn_period_s = phase.period_s;
    bool new_stride = last_phase_ >= 0.0 && ph < last_phase_ - 0.5, hold = false;
    double dphi = last_phase_ >= 0.0 && ph >= last_phase_ ? ph - last_phase_ : 0.0;
    if (by_strike) {
      const bool first = last_strikes_ < 0;
      new_stride = !first && phase.strikes != last_strikes_;
      learn_period_s = stride_period_s_;  // the rate the ending stride's phase ran at
      if (first || new_stride) {
        // The first two strikes seen take the reference's period outright (at the first it may be the
        // reference's initial guess, at the second it is a measured interval), later ones are smoothed.
        stride_period_s_ = strikes_seen_ >= 2
                               ? stride_period_s_ + pm.period_smoothing * (phase.period_s - stride_period_s_)
                               : phase.period_s;
        ++strikes_seen_;
        since_strike_s_ = ph * phase.period_s;  // the reference's phase counts from the (back-dated) strike
      } else {
        since_strike_s_ += p_.dt_s;
      }
      last_strikes_ = phase.strikes;
      rate = 1.0 / stride_period_s_;
      phi = since_strike_s_ * rate;
      dphi = first || new_stride ? 0.0 : p_.dt_s * rate;
      if (phi >= 1.0 + phase.phase_at_strike) {  // past the expected end of the stride: held until the strike
        hold = true;
        phi = 1.0 + phase.phase_at_strike;  // the stride's end (phase 0 only when the sensor fires at the strike)
        dphi = 0.0;
      }
    }
    if (new_stride) {
      const bool saturated_stride =
          static_cast<double>(acc_saturated_) > pm.max_saturated_fraction * static_cast<double>(acc_ticks_);
      const bool phase_moved = std::abs(phase.phase_at_strike - last_phase_at_strike_) > pm.max_phase_at_strike_change;
      if (acc_valid_ && acc_dphi_ >= pm.min_stride_phase && !saturated_stride && !phase_moved)
        learn_phase_model(learn_period_s);
      acc_.fill(0.0);
      acc_dphi_ = 0.0;
      acc_ticks_ = 0;
      acc_saturated_ = 0;
      acc_valid_ = true;  // the first (partial) stride after a reset is not learned from
    }
    last_phase_at_strike_ = phase.phase_at_strike;
    const PhaseSeriesValue fv = phase_series(psi_.data(), Jp, phi);
    f = fv.v;
    fd = hold ? 0.0 : fv.dv * rate;
    fdd = hold ? 0.0 : fv.d2v * rate * rate;
    if (!pm.psi0.empty() &&
        (phase.prior_weight != 1.0 || phase.prior_weight_rate != 0.0 || phase.prior_weight_acc != 0.0)) {
      // f - (1 - w) psi0^T h, differentiated with w(t) (Leibniz).
      const PhaseSeriesValue p0 = phase_series(pm.psi0.data(), Jp, phi);
      const double off = 1.0 - phase.prior_weight, w1 = phase.prior_weight_rate, w2 = phase.prior_weight_acc;
      const double p0d = hold ? 0.0 : p0.dv * rate, p0dd = hold ? 0.0 : p0.d2v * rate * rate;
      f -= off * p0.v;
      fd += -off * p0d + w1 * p0.v;
      fdd += -off * p0dd + 2.0 * w1 * p0d + w2 * p0.v;
    }
    // accumulate theta_hat^T zeta h(phi) dphi for the stride (rectangle rule on the phase advance)
    if (dphi > 0.0 && blend_.weight(static_cast<double>(tick_) * p_.dt_s) >= 1.0) {
      const double y = s * dphi;
      acc_[0] += y;
      for_each_harmonic(phi, Jp, [&](int j, double cj, double sj) {
        acc_[static_cast<std::size_t>(2 * j - 1)] += y * cj;
        acc_[static_cast<std::size_t>(2 * j)] += y * sj;
      });
      acc_dphi_ += dphi;
    } else if (dphi > 0.0) {
      acc_valid_ = false;  // blending: the stride is not learned from
    }
    ++acc_ticks_;
    if (actuator_saturated) ++acc_saturated_;
    last_phase_ = ph;
  }

  const double K1 = K_(0), K2 = K_(1);
  const double beta = thl - K2;  // theta_hat^T l - K B: gain of varpi in de_2/dt

  // --- step 1: x and virtual control alpha_1 = (a_3 z_t)_desired, eq. 4.13-4.16 -------------
  const Eigen::Vector2d x(z2 - r.z_m, v2 - r.dz_mps);
  const double alpha1 = g + a3 * r.z_m + r.d2z_mps2 - s - f + K1 * x(0) + K2 * x(1);  // eq. 4.16 (+ f)
  const double e2 = a3 * z1 - alpha1;                                                 // eq. 4.17
  const Eigen::Vector2d Gam = Ac_ * x + Eigen::Vector2d(0.0, e2);                     // Gamma = (A+BK)x + B e_2
  const double p = P_(1, 0) * x(0) + P_(1, 1) * x(1);                                 // x^T P B

  // --- step 2: alpha_2 (eq. 4.20 re-derived), tuning function tau_2 (= Lambda) -----------------
  const double h = th_.dot(Xi_);  // theta_hat^T Xi
  const double zGz = zeta_.dot(gamma_.cwiseProduct(zeta_));
  const double c = p + e2 * beta;  // tau_2 = c zeta
  const double KGam = K_.dot(Gam.transpose());
  const double alpha2 = a3 * r.dz_mps + r.d3z_mps3 + KGam - h - fd - c * zGz - p - ke2 * e2 - k2 * beta * beta * e2;
  const double e3 = a3 * v1 - alpha2;

  // --- time derivative of alpha_2 = D (known) + mu varpi + (d alpha_2/d theta_hat) dtheta_hat --
  // varpi = a_4 d - theta_hat^T zeta = theta~^T zeta + theta^T delta: dx/dt = Gam + B varpi,
  // dzeta/dt = Xi + l varpi.
  const double Dalpha1 = a3 * r.dz_mps + r.d3z_mps3 - h - fd + KGam;
  const double De2 = a3 * v1 - Dalpha1;  // We2 = beta
  const Eigen::Vector2d DGam = Ac_ * Gam + Eigen::Vector2d(0.0, De2);
  const Eigen::Vector2d WGam = Ac_.col(1) + Eigen::Vector2d(0.0, beta);
  const double Dp = P_(1, 0) * Gam(0) + P_(1, 1) * Gam(1);
  const double Wp = P_(1, 1);
  // DXi = G Xi + l h, WXi = G l + l thl
  const double Dh = th_.dot(G * Xi_) + thl * h;
  const double Wh = th_.dot(G * l) + thl * thl;
  const double Dc = Dp + beta * De2;
  const double Wc = Wp + beta * beta;
  const double zGXi = zeta_.dot(gamma_.cwiseProduct(Xi_));
  const double zGl = zeta_.dot(gamma_.cwiseProduct(l));
  const double Dtz = Dc * zGz + 2.0 * c * zGXi;
  const double Wtz = Wc * zGz + 2.0 * c * zGl;
  const double Dalpha2 = a3 * r.d2z_mps2 + r.d4z_mps4 + K_.dot(DGam.transpose()) - Dh - fdd - Dtz - Dp - ke2 * De2 -
                         k2 * beta * beta * De2;
  const double mu = K_.dot(WGam.transpose()) - Wh - Wtz - Wp - ke2 * beta - k2 * beta * beta * beta;
  // d alpha_2 / d theta_hat (as a column)
  dA2_ = (K2 - thl - zGz * beta - ke2 - k2 * beta * beta) * zeta_ - Gz_ - (s + zGz * e2 + 2.0 * k2 * beta * e2) * l;

  // --- update law, eq. 4.22: dtheta_hat/dt = Gamma tau_3, tau_3 = tau_2 - mu e_3 zeta ----------
  tau3_ = (c - mu * e3) * zeta_;
  thdot_ = gamma_.cwiseProduct(tau3_);
  // Robust modifications: hold while saturated (anti-windup) and, when theta_hat was carried over
  // from an earlier arming, through the arming transient (the start-up blend and, with a phase
  // model, the rest of the stride armed in; kept across armings, theta_hat would otherwise collect
  // one transient per arming), project onto the box. The rate used below (tuning-function term of
  // u) is the one actually applied.
  const bool starting = hold_transient_ && (blend_.weight(static_cast<double>(tick_) * p_.dt_s) < 1.0 ||
                                            (Jp > 0 && phase_ok && !acc_valid_));
  if ((starting || (actuator_saturated && p_.gains.freeze_on_saturation)) && (thdot_.array() != 0.0).any()) {
    thdot_.setZero();
    ++frozen_ticks_;
  }
  if (project_update(th_, thdot_, p_.dt_s, th_lo_, th_hi_, th_next_)) {
    thdot_ = (th_next_ - th_) / p_.dt_s;
    ++projected_ticks_;
  }

  // --- step 3: force, eq. 4.21 re-derived -------------------------------------------------------
  const double u = Dalpha2 + dA2_.dot(thdot_) - e2 + mu * e2 * zGz - (ke3 + k3 * mu * mu) * e3;
  // u = a_3 d^2 z_t/dt^2 = a_3 (-g - a_1 (z_t - z_h) + a_2 F), eq. 4.1
  const double F = pl.m1_kg * (u / a3 + g) + pl.k_npm * (z1 - z2);
  const double d_hat = (s + f) / pl.a4();  // observer + phase model

  if (!std::isfinite(F) || !std::isfinite(d_hat) || !thdot_.allFinite() || !zeta_.allFinite())
    return faulted_output(AdaptiveFault::NonFiniteState);
  if (std::abs(d_hat) > p_.d_hat_fault_n) return faulted_output(AdaptiveFault::EstimateBlowUp);
  if (std::abs(F) > p_.force_fault_n) return faulted_output(AdaptiveFault::ForceOutOfRange);

  // --- advance estimator states to the next tick ---------------------------------------------
  // The observer is given the phase model's f as a known force (eq. 4.10 with a_3 (z_t - z_h) + f in
  // place of a_3 (z_t - z_h)): theta_hat^T zeta estimates the rest of a_4 d.
  obs_.advance(v2, z1 - z2 + f / a3);
  th_ = th_next_;
  ++tick_;
  if (!th_.allFinite()) return faulted_output(AdaptiveFault::NonFiniteState);
  if (th_.cwiseAbs().maxCoeff() > theta_fault_abs_) return faulted_output(AdaptiveFault::EstimateBlowUp);

  AdaptiveLawOutput o;
  o.force_n = F;
  o.d_hat_n = d_hat;
  o.e1_m = x(0);
  o.e1dot_mps = x(1);
  o.e2 = e2;
  o.e3 = e3;
  o.blend = blend_.weight(t);
  return o;
}

}  // namespace talus::adaptive
