// Phase-indexed disturbance model (issue 18, not in the thesis; docs/controllers-adaptive.md,
// "Phase-harmonic disturbance model"): f = psi_hat^T h(phi) as a known force in eq. 4.2, learned
// stride by stride from the observer.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "talus/adaptive/backstepping_law.hpp"
#include "thesis_harness.hpp"

using namespace talus::adaptive;
using namespace talus::adaptive::harness;

namespace {

double wrap(double t, double T) { return t / T - std::floor(t / T); }

}  // namespace

TEST(PhaseSeries, IsTheFourierSeriesWithItsPhaseDerivatives) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int J = 5;
  double c[2 * J + 1];
  for (double& v : c) v = u(rng);
  for (double ph : {0.0, 0.13, 0.5, 0.77, 0.999}) {
    double v = c[0];
    for (int j = 1; j <= J; ++j)
      v += c[2 * j - 1] * std::cos(2 * M_PI * j * ph) + c[2 * j] * std::sin(2 * M_PI * j * ph);
    const PhaseSeriesValue o = phase_series(c, J, ph);
    EXPECT_NEAR(o.v, v, 1e-12);
    const double h = 1e-5;
    const PhaseSeriesValue a = phase_series(c, J, ph - h), b = phase_series(c, J, ph + h);
    EXPECT_NEAR(o.dv, (b.v - a.v) / (2 * h), 1e-5 * (1 + std::abs(o.dv)));
    EXPECT_NEAR(o.d2v, (b.dv - a.dv) / (2 * h), 1e-4 * (1 + std::abs(o.d2v)));
  }
}

TEST(PhaseModel, OffLeavesTheLawAsItWas) {
  // harmonics = 0 (the default): the phase input changes nothing, to the bit.
  const AdaptiveLawParams p = recommended_params(1);
  AdaptiveBacksteppingLaw a(p), b(p);
  PlantState x{0.002, 0.0, 0.0, 0.0};
  auto d = [](double t) { return thesis_disturbance_n(t, 1.0, 80.0); };
  for (long i = 0; i < 20000; ++i) {
    const double t = i * p.dt_s;
    const auto oa = a.step(SeaMeasurement{x.z1, x.v1, x.z2, x.v2}, thesis_reference(t, 1.0));
    const auto ob =
        b.step(SeaMeasurement{x.z1, x.v1, x.z2, x.v2}, thesis_reference(t, 1.0), false, GaitPhase{wrap(t, 1.0), 1.0});
    ASSERT_EQ(oa.force_n, ob.force_n) << i;
    x = rk4_step(p.plant, x, oa.force_n, t, p.dt_s, d);
  }
  EXPECT_EQ(b.phase_model_updates(), 0u);
}

namespace {

struct LyapunovRun {
  double worst_rise = 0, sum_rise = 0, fall = 0, Verr0 = 0, Verr_end = 0, e23_tail = 0;
  std::uint64_t updates = 0;
};

// As Law.LyapunovFunctionDecreasesForInClassDisturbance, with the heel force d = d_in_class +
// scale * f(phi)/a_4 and the law given f = scale * psi^T h(phi) exactly (psi0; no stride ends inside).
LyapunovRun lyapunov_run(double scale) {
  AdaptiveLawParams p = recommended_params(1);
  p.blend_time_s = 0.0;
  p.gains.gamma = 1e-11;
  const PlantModel& pm = p.plant;
  const ObserverPair pr = design_observer(p.observer);
  const std::vector<double> w{2 * M_PI};
  const auto din = start_observer_on_disturbance(p, pr, w);
  const VecN theta = theta_for_frequencies(pr, w);
  const double T = 1.0;
  // A stride-periodic force with fast harmonics (up to 6 per stride), in a_4 d units [m/s^2].
  p.phase_model.harmonics = 6;
  p.phase_model.psi0 = {0.0, 300.0, -200.0, 150.0, 100.0, -120.0, 80.0, 60.0, -50.0, 40.0, 30.0, -20.0, 25.0};
  for (double& v : p.phase_model.psi0) v *= scale;
  const std::vector<double> psi = p.phase_model.psi0;
  p.force_fault_n = 1e9;  // the nut starts where the in-class force alone wants it: a large first correction
  AdaptiveBacksteppingLaw law(p);
  const double t0 = 0.1;  // phase 0.1 .. 0.5: no stride end, psi_hat stays psi
  // in-class part from t = 0 (zeta(0) is on it), the phase part at phi = t / T + t0
  auto d = [&](double t) { return din(t) + phase_series(psi.data(), 6, wrap(t + t0, T)).v / pm.a4(); };
  PlantState x{0.004, 0.0, 0.0, 0.0};
  LyapunovRun r;
  double V0 = -1, Vprev = -1;
  const long n = 40000;
  for (long i = 0; i < n; ++i) {
    const double t = i * p.dt_s;
    const VecN th_before = law.theta_hat();
    const AdaptiveLawOutput o = law.step(SeaMeasurement{x.z1, x.v1, x.z2, x.v2}, thesis_reference(t, 1.0), false,
                                         GaitPhase{wrap(t + t0, T), T});
    EXPECT_FALSE(o.fault) << to_string(o.reason) << " at tick " << i;
    if (o.fault) break;
    const Eigen::Vector2d xe(o.e1_m, o.e1dot_mps);
    const VecN tt = theta - th_before;
    const double Verr = 0.5 * xe.dot(law.P() * xe) + 0.5 * o.e2 * o.e2 + 0.5 * o.e3 * o.e3;
    const double V = Verr + 0.5 * tt.squaredNorm() / p.gains.gamma;
    if (V0 < 0) V0 = V, r.Verr0 = Verr;
    if (Vprev >= 0) {
      r.worst_rise = std::max(r.worst_rise, V - Vprev);
      r.sum_rise += std::max(0.0, V - Vprev);
    }
    Vprev = V;
    r.Verr_end = Verr;
    if (i >= n - 10000) r.e23_tail = std::max(r.e23_tail, std::abs(o.e2) + std::abs(o.e3) / 1e3);
    x = rk4_step(pm, x, o.force_n, t, p.dt_s, d);
  }
  r.fall = V0 - Vprev;
  r.updates = law.phase_model_updates();
  return r;
}

}  // namespace

TEST(PhaseModel, LyapunovFunctionDecreasesWithAKnownPhaseForce) {
  // The f, df/dt, d^2f/dt^2 terms of alpha_1, alpha_2 and u must keep V (eq. 4.19) non-increasing
  // and the error coordinates as small as without the force: a wrong derivative leaves a
  // persistent forcing of e_2 / e_3.
  const LyapunovRun none = lyapunov_run(0.0), with = lyapunov_run(1.0);
  std::printf(
      "V: worst one-tick rise %g, summed rises %g, fall %g, error energy %g -> %g; tail |e2|+|e3|/1e3 %g "
      "(without the force %g)\n",
      with.worst_rise, with.sum_rise, with.fall, with.Verr0, with.Verr_end, with.e23_tail, none.e23_tail);
  EXPECT_EQ(with.updates, 0u);
  EXPECT_LT(with.worst_rise, 1e-3 * with.Verr0);
  EXPECT_LT(with.sum_rise, 0.01 * with.fall);
  EXPECT_LT(with.Verr_end, 1e-3 * with.Verr0);
  EXPECT_LT(with.e23_tail, 2.0 * none.e23_tail + 1e-9);
}

namespace {

struct StrideRun {
  double e_rms_last = 0.0;     // heel error over the last stride [m]
  double dhat_err_last = 0.0;  // RMS of d_hat - d over the last stride [N]
  std::uint64_t updates = 0;
  std::vector<double> psi;
};

// The thesis plant and reference, the Appendix C ground reaction (stance series + 10 N swing: a jump
// at 60 % of the stride, all harmonics), the observer slow (poles ~20 rad/s, as shipped for the
// realistic plant) and gamma = 0: what the observer lags, only the phase model can take.
StrideRun run_strides(int harmonics, int strides, double rate, bool saturated = false, double bound = 2e4) {
  AdaptiveLawParams p = recommended_params(1);
  p.dt_s = 1e-4;
  p.gains.gamma = 0.0;
  p.theta_prior_period_s = 1.0;  // theta_hat = theta of the stride harmonic (as shipped): d_hat = theta^T zeta
  p.observer.poles_radps = {-22.0, -19.0, -20.0};
  p.phase_model.harmonics = harmonics;
  p.phase_model.learning_rate = rate;
  p.phase_model.bound_mps2 = bound;
  p.phase_model.max_saturated_fraction = 0.35;
  AdaptiveBacksteppingLaw law(p);
  const double T = 1.0;
  auto d = [](double t) { return thesis_disturbance_n(t, 1.0, 80.0); };
  PlantState x{};
  StrideRun r;
  const long n = static_cast<long>(strides * T / p.dt_s);
  const long last = static_cast<long>((strides - 1) * T / p.dt_s);
  double se = 0.0, sd = 0.0;
  for (long i = 0; i < n; ++i) {
    const double t = i * p.dt_s;
    const auto o =
        law.step(SeaMeasurement{x.z1, x.v1, x.z2, x.v2}, thesis_reference(t, T), saturated, GaitPhase{wrap(t, T), T});
    EXPECT_FALSE(o.fault);
    if (o.fault) break;
    if (i >= last) {
      se += o.e1_m * o.e1_m;
      sd += (o.d_hat_n - d(t)) * (o.d_hat_n - d(t));
    }
    if (harmonics > 0) {
      for (int k = 0; k <= 2 * harmonics; ++k) {
        EXPECT_LE(std::abs(law.phase_model()[k]), bound);
      }
    }
    x = rk4_step(p.plant, x, o.force_n, t, p.dt_s, d);
  }
  r.e_rms_last = std::sqrt(se / static_cast<double>(n - last));
  r.dhat_err_last = std::sqrt(sd / static_cast<double>(n - last));
  r.updates = law.phase_model_updates();
  r.psi.assign(law.phase_model(), law.phase_model() + 2 * harmonics + 1);
  return r;
}

}  // namespace

TEST(PhaseModel, LearnsTheStridePeriodicDisturbanceTheObserverLags) {
  const StrideRun off = run_strides(0, 6, 0.5);
  const StrideRun on = run_strides(8, 6, 0.5);
  std::printf(
      "observer alone: e_rms %.3f mm, d_hat err %.1f N; with the phase model (J 8, %llu strides learned): "
      "%.3f mm, %.1f N\n",
      off.e_rms_last * 1e3, off.dhat_err_last, static_cast<unsigned long long>(on.updates), on.e_rms_last * 1e3,
      on.dhat_err_last);
  EXPECT_EQ(on.updates, 4u);  // strides 2..5 end (the first, partial one is not learned from)
  EXPECT_LT(on.dhat_err_last, 0.5 * off.dhat_err_last);
  EXPECT_LT(on.e_rms_last, 0.5 * off.e_rms_last);
  // psi_hat approaches the Fourier coefficients of a_4 d (the regressor's true parameters).
  const double a4 = recommended_params(1).plant.a4();
  const int N = 4000;
  double c0 = 0.0, c1 = 0.0, s1 = 0.0;
  for (int i = 0; i < N; ++i) {
    const double ph = (i + 0.5) / N, v = a4 * thesis_disturbance_n(ph, 1.0, 80.0);
    c0 += v / N;
    c1 += 2.0 * v * std::cos(2 * M_PI * ph) / N;
    s1 += 2.0 * v * std::sin(2 * M_PI * ph) / N;
  }
  std::printf("psi_hat c0 %.0f (true %.0f), cos1 %.0f (%.0f), sin1 %.0f (%.0f) [m/s^2]\n", on.psi[0], c0, on.psi[1], c1,
              on.psi[2], s1);
  EXPECT_NEAR(on.psi[1], c1, 0.1 * std::abs(c1));
  EXPECT_NEAR(on.psi[2], s1, 0.1 * std::abs(s1));
}

TEST(PhaseModel, StaysInTheBoxAndLearnsNothingFromSaturatedStrides) {
  // Anti-windup: every tick saturated (more than max_saturated_fraction of every stride): no update.
  const StrideRun sat = run_strides(8, 4, 0.5, /*saturated=*/true);
  EXPECT_EQ(sat.updates, 0u);
  for (double v : sat.psi) EXPECT_EQ(v, 0.0);
  // Projection: a box far smaller than the coefficients (every tick checked in run_strides).
  const StrideRun boxed = run_strides(8, 4, 1.0, false, 50.0);
  EXPECT_GT(boxed.updates, 0u);
  int at_face = 0;
  for (double v : boxed.psi) at_face += std::abs(std::abs(v) - 50.0) < 1e-9 ? 1 : 0;
  EXPECT_GT(at_face, 0);
}

TEST(PhaseModel, OutlivesADisarmButNotAFault) {
  // What was learned over strides is the wearer's: an arming (reset) keeps psi_hat and theta_hat, so
  // the strides after a re-arm do not learn them again; a fault starts from psi0 and theta_hat(0).
  AdaptiveLawParams p = recommended_params(1);
  p.dt_s = 1e-4;
  p.theta_prior_period_s = 1.0;
  p.observer.poles_radps = {-22.0, -19.0, -20.0};
  p.phase_model.harmonics = 8;
  AdaptiveBacksteppingLaw law(p);
  auto d = [](double t) { return thesis_disturbance_n(t, 1.0, 80.0); };
  PlantState x{};
  for (long i = 0; i < static_cast<long>(4.0 / p.dt_s); ++i) {
    const double t = i * p.dt_s;
    const auto o =
        law.step(SeaMeasurement{x.z1, x.v1, x.z2, x.v2}, thesis_reference(t, 1.0), false, GaitPhase{wrap(t, 1.0), 1.0});
    ASSERT_FALSE(o.fault);
    x = rk4_step(p.plant, x, o.force_n, t, p.dt_s, d);
  }
  ASSERT_GT(law.phase_model_updates(), 0u);
  const std::vector<double> learned(law.phase_model(), law.phase_model() + 17);
  EXPECT_GT(std::abs(learned[1]), 100.0);
  const VecN theta_learned = law.theta_hat();
  const VecN theta0 = AdaptiveBacksteppingLaw(p).theta_hat();
  ASSERT_GT((theta_learned - theta0).cwiseAbs().maxCoeff(), 0.0) << "gamma > 0 adapts";
  law.reset();
  EXPECT_EQ(std::vector<double>(law.phase_model(), law.phase_model() + 17), learned) << "kept across a disarm";
  EXPECT_EQ(law.theta_hat(), theta_learned) << "kept across a disarm";
  // Carried over, theta_hat is held through the arming transient (the start-up blend, 0.1 s here).
  ASSERT_GT(p.blend_time_s, 0.05);
  for (long i = 0; i < static_cast<long>(0.05 / p.dt_s); ++i) {
    const double t = 4.0 + i * p.dt_s;
    const auto o =
        law.step(SeaMeasurement{x.z1, x.v1, x.z2, x.v2}, thesis_reference(t, 1.0), false, GaitPhase{wrap(t, 1.0), 1.0});
    ASSERT_FALSE(o.fault);
    x = rk4_step(p.plant, x, o.force_n, t, p.dt_s, d);
  }
  EXPECT_EQ(law.theta_hat(), theta_learned) << "held while blending in";
  law.reset();
  law.step(SeaMeasurement{std::nan(""), 0.0, 0.0, 0.0}, thesis_reference(0.0, 1.0), false, GaitPhase{0.0, 1.0});
  ASSERT_TRUE(law.faulted());
  law.reset();
  for (int k = 0; k < 17; ++k) EXPECT_EQ(law.phase_model()[k], 0.0) << "after a fault, psi0 (empty = 0)";
  EXPECT_EQ(law.theta_hat(), theta0) << "after a fault, theta_hat(0)";
}

TEST(PhaseModel, InvalidConfigurationsThrow) {
  AdaptiveLawParams p = recommended_params(1);
  p.phase_model.harmonics = kMaxPhaseHarmonics + 1;
  EXPECT_THROW(AdaptiveBacksteppingLaw{p}, std::invalid_argument);
  p.phase_model.harmonics = 4;
  p.phase_model.learning_rate = 0.0;
  EXPECT_THROW(AdaptiveBacksteppingLaw{p}, std::invalid_argument);
  p.phase_model.learning_rate = 0.5;
  p.phase_model.psi0 = {1.0, 2.0};
  EXPECT_THROW(AdaptiveBacksteppingLaw{p}, std::invalid_argument);
  p.phase_model.psi0.clear();
  p.phase_model.forgetting = 1.5;
  EXPECT_THROW(AdaptiveBacksteppingLaw{p}, std::invalid_argument);
  p.phase_model.forgetting = 0.1;
  EXPECT_NO_THROW(AdaptiveBacksteppingLaw{p});
  for (double smoothing : {0.0, -0.1, 1.5, std::nan("")}) {
    p.phase_model.period_smoothing = smoothing;
    EXPECT_THROW(AdaptiveBacksteppingLaw{p}, std::invalid_argument) << smoothing;
  }
}

namespace {

// Strides of varying length: the App. C ground reaction runs in each stride's own phase (time since
// its strike / its length), and the law gets what the FSR reference gives it: the phase on the last
// stride's length, wrapping at 1 (before the strike of a longer stride), and the strikes counted.
struct JitterRun {
  double e_rms = 0.0;  // heel error over the last `scored` strides [m]
  double d_err = 0.0;  // RMS of d_hat - d there [N]
  std::uint64_t updates = 0;
};
// phase0: the reference's phase at each strike (its phase at detection, GaitPhase::phase_at_strike).
JitterRun run_jittered(const std::vector<double>& periods_s, int scored, bool strike_phase, double smoothing,
                       double phase0 = 0.0) {
  AdaptiveLawParams p = recommended_params(1);
  p.dt_s = 1e-4;
  p.gains.gamma = 0.0;
  p.theta_prior_period_s = 1.0;
  p.observer.poles_radps = {-22.0, -19.0, -20.0};
  p.phase_model.harmonics = 8;
  p.phase_model.learning_rate = 0.1;
  p.phase_model.forgetting = 0.1;
  p.phase_model.strike_phase = strike_phase;
  p.phase_model.period_smoothing = smoothing;
  AdaptiveBacksteppingLaw law(p);
  std::vector<double> start{0.0};  // strike times
  for (double T : periods_s) start.push_back(start.back() + T);
  const auto stride_at = [&](double t) {
    std::size_t k = 0;
    while (k + 1 < periods_s.size() && t >= start[k + 1]) ++k;
    return k;
  };
  auto d = [&](double t) {
    const std::size_t k = stride_at(t);
    return thesis_disturbance_n(t - start[k], periods_s[k], 80.0);
  };
  const std::size_t first_scored = periods_s.size() - static_cast<std::size_t>(scored);
  PlantState x{};
  JitterRun r;
  double se = 0.0, sd = 0.0;
  long n_scored = 0;
  const long n = static_cast<long>(start.back() / p.dt_s);
  for (long i = 0; i < n; ++i) {
    const double t = i * p.dt_s;
    const std::size_t k = stride_at(t);
    const double T_est = k == 0 ? 1.0 : periods_s[k - 1];  // the reference's period: the last stride
    const double ph = wrap(t - start[k] + phase0 * T_est, T_est);
    const auto o = law.step(SeaMeasurement{x.z1, x.v1, x.z2, x.v2}, thesis_reference(t, 1.0), false,
                            GaitPhase{ph, T_est, static_cast<std::int64_t>(k) + 1, phase0});
    EXPECT_FALSE(o.fault) << to_string(o.reason);
    if (o.fault) break;
    if (k >= first_scored) {
      se += o.e1_m * o.e1_m;
      sd += (o.d_hat_n - d(t)) * (o.d_hat_n - d(t));
      ++n_scored;
    }
    x = rk4_step(p.plant, x, o.force_n, t, p.dt_s, d);
  }
  r.e_rms = std::sqrt(se / static_cast<double>(n_scored));
  r.d_err = std::sqrt(sd / static_cast<double>(n_scored));
  r.updates = law.phase_model_updates();
  return r;
}

std::vector<double> jittered_periods(int n, double spread, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-spread, spread);
  std::vector<double> T;
  for (int i = 0; i < n; ++i) T.push_back(1.0 + u(rng));
  return T;
}

}  // namespace

TEST(PhaseModel, StrikeLockedPhaseKeepsTheGainUnderStrideVariability) {
  // +-10 % stride lengths: on the wrapped reference phase the model's heel-strike part lands in late
  // swing of every longer stride; locked to the strike it does not, and over the law's mean period the
  // push-off lands nearer its place (the mean predicts an independent stride better than the last one).
  const std::vector<double> T = jittered_periods(24, 0.10, 5);
  const JitterRun wrapped = run_jittered(T, 12, false, 1.0);
  const JitterRun locked = run_jittered(T, 12, true, 1.0);
  const JitterRun smoothed = run_jittered(T, 12, true, 0.3);
  std::printf(
      "+-10 %% strides, last 12: wrapped phase %.3f mm / %.1f N, strike-locked %.3f mm / %.1f N, with mean period "
      "%.3f mm / %.1f N\n",
      wrapped.e_rms * 1e3, wrapped.d_err, locked.e_rms * 1e3, locked.d_err, smoothed.e_rms * 1e3, smoothed.d_err);
  // Measured: 1.619 mm / 50.4 N wrapped, 1.578 / 49.1 locked, 1.449 / 45.0 with the mean period.
  EXPECT_GE(locked.updates, 20u);
  EXPECT_LT(locked.e_rms, wrapped.e_rms);
  EXPECT_LT(locked.d_err, wrapped.d_err);
  EXPECT_LT(smoothed.e_rms, 0.93 * wrapped.e_rms);
  EXPECT_LT(smoothed.d_err, 0.93 * wrapped.d_err);
}

TEST(PhaseModel, StrikeLockedPhaseOnConstantStridesLearnsAsTheWrappedOne) {
  // Identical strides: the phase since the strike is the reference's phase, the strike its wrap.
  const std::vector<double> T(12, 1.0);
  const JitterRun wrapped = run_jittered(T, 4, false, 1.0);
  const JitterRun locked = run_jittered(T, 4, true, 0.3);
  std::printf("constant strides, last 4: wrapped phase %.3f mm / %.1f N, strike-locked %.3f mm / %.1f N\n",
              wrapped.e_rms * 1e3, wrapped.d_err, locked.e_rms * 1e3, locked.d_err);
  EXPECT_EQ(locked.updates, wrapped.updates);
  EXPECT_NEAR(locked.e_rms, wrapped.e_rms, 0.03 * wrapped.e_rms);
  EXPECT_NEAR(locked.d_err, wrapped.d_err, 0.03 * wrapped.d_err);
}

TEST(PhaseModel, StrikeLockedPhaseWithAPhaseAtDetectionLearnsAsTheWrappedOne) {
  // The reference gives each strike the phase 0.1 (the sensor fires 10 % into the stride): the stride
  // runs from 0.1 to 1.1, so on constant strides the strike-locked model is the wrapped one and must
  // not hold over the stride's last tenth. Holding past phase 1 instead gave 0.994 mm / 31.0 N here
  // (not the wrapped model), and on the realistic plant with the learned phase 2.91 mm against 2.35
  // (docs/controllers-adaptive.md, "Learned phase at detection").
  const std::vector<double> T(12, 1.0);
  const JitterRun wrapped = run_jittered(T, 4, false, 1.0, 0.1);
  const JitterRun locked = run_jittered(T, 4, true, 0.3, 0.1);
  std::printf(
      "constant strides, phase 0.1 at the strike, last 4: wrapped phase %.3f mm / %.1f N, strike-locked %.3f mm / "
      "%.1f N\n",
      wrapped.e_rms * 1e3, wrapped.d_err, locked.e_rms * 1e3, locked.d_err);
  // The wrapped phase also counts its first wrap, 0.9 into the first stride, as a stride.
  EXPECT_NEAR(static_cast<double>(locked.updates), static_cast<double>(wrapped.updates), 1.0);
  EXPECT_NEAR(locked.e_rms, wrapped.e_rms, 0.03 * wrapped.e_rms);
  EXPECT_NEAR(locked.d_err, wrapped.d_err, 0.03 * wrapped.d_err);
}

TEST(PhaseModel, StrikeLockedPhaseWithoutStrikesIsTheWrappedPhase) {
  // strike_phase needs the strikes (GaitPhase::strikes); without them (-1) the law runs as before, to the bit.
  AdaptiveLawParams p = recommended_params(1);
  p.phase_model.harmonics = 4;
  p.phase_model.max_saturated_fraction = 1.0;
  AdaptiveLawParams q = p;
  q.phase_model.strike_phase = true;
  q.phase_model.period_smoothing = 0.3;
  AdaptiveBacksteppingLaw a(p), b(q);
  PlantState x{0.002, 0.0, 0.0, 0.0};
  auto d = [](double t) { return thesis_disturbance_n(t, 1.0, 80.0); };
  for (long i = 0; i < 300000; ++i) {
    const double t = i * p.dt_s;
    const GaitPhase g{wrap(t, 1.0), 1.0};
    const auto oa = a.step(SeaMeasurement{x.z1, x.v1, x.z2, x.v2}, thesis_reference(t, 1.0), false, g);
    const auto ob = b.step(SeaMeasurement{x.z1, x.v1, x.z2, x.v2}, thesis_reference(t, 1.0), false, g);
    ASSERT_EQ(oa.force_n, ob.force_n) << i;
    x = rk4_step(p.plant, x, oa.force_n, t, p.dt_s, d);
  }
  EXPECT_GE(b.phase_model_updates(), 1u);
}

TEST(PhaseModel, StrikeLockedModelHoldsAtTheStridesEndWhenTheStrikeIsLate) {
  // The reference gives the strike the phase 0.1, so the stride runs from 0.1 to 1.1. A longer stride
  // (no strike by then) holds the model at its value at 1.1, the same point of the cycle as 0.1:
  // f = psi^T h(phi) must not jump. Holding at phase 0 instead stepped f by psi_1 (cos 0.2 pi - 1) m2,
  // here 19 N, at every late strike with a learned phase at detection.
  AdaptiveLawParams p = recommended_params(1);
  p.dt_s = 1e-4;
  p.gains.gamma = 0.0;
  p.phase_model.harmonics = 1;
  p.phase_model.strike_phase = true;
  p.phase_model.psi0 = {0.0, 200.0, 0.0};  // f = 200 cos(2 pi phi) [m/s^2]: +-100 N on the 0.5 kg heel
  p.force_fault_n = 1e9;                   // the start from rest against it asks a lot; f is what is tested
  AdaptiveBacksteppingLaw law(p);
  PlantState x{};
  double last = 0.0, max_step = 0.0, step_at_hold = 0.0;
  for (long i = 0; i < static_cast<long>(1.3 / p.dt_s); ++i) {  // one strike at 0, none at 1.0
    const double t = i * p.dt_s;
    const GaitPhase g{std::fmod(0.1 + t, 1.0), 1.0, 1, 0.1};
    const auto o = law.step(SeaMeasurement{x.z1, x.v1, x.z2, x.v2}, thesis_reference(t, 1.0), false, g);
    ASSERT_FALSE(o.fault) << to_string(o.reason);
    if (i > 0) {
      const double s = std::abs(o.d_hat_n - last);
      if (t > 0.3) max_step = std::max(max_step, s);
      if (std::abs(t - 1.0) < 1.5 * p.dt_s) step_at_hold = std::max(step_at_hold, s);
    }
    last = o.d_hat_n;
    x = rk4_step(p.plant, x, o.force_n, t, p.dt_s, [](double) { return 0.0; });
  }
  std::printf("d_hat step at the stride's end %.3f N, largest step after 0.3 s %.3f N\n", step_at_hold, max_step);
  EXPECT_LT(step_at_hold, 2.0);
  EXPECT_LT(max_step, 2.0);
}

TEST(PhaseModel, AStrideRunOnAMovingPhaseAtDetectionIsNotLearnedFrom) {
  // The learned phase at detection moves by 0.01 at every strike (the reference is being retimed):
  // with max_phase_at_strike_change 0.005 no stride is learned from; with the default (1) each is.
  auto updates = [](double max_change) {
    AdaptiveLawParams p = recommended_params(1);
    p.dt_s = 1e-4;
    p.phase_model.harmonics = 4;
    p.phase_model.strike_phase = true;
    p.phase_model.max_phase_at_strike_change = max_change;
    AdaptiveBacksteppingLaw law(p);
    PlantState x{};
    auto d = [](double t) { return thesis_disturbance_n(t, 1.0, 80.0); };
    for (long i = 0; i < static_cast<long>(8.0 / p.dt_s); ++i) {
      const double t = i * p.dt_s;
      const auto k = static_cast<std::int64_t>(t);  // a strike every second
      const double at_strike = 0.01 * static_cast<double>(k);
      const GaitPhase g{std::fmod(at_strike + (t - static_cast<double>(k)), 1.0), 1.0, k + 1, at_strike};
      const auto o = law.step(SeaMeasurement{x.z1, x.v1, x.z2, x.v2}, thesis_reference(t, 1.0), false, g);
      EXPECT_FALSE(o.fault) << to_string(o.reason);
      x = rk4_step(p.plant, x, o.force_n, t, p.dt_s, d);
    }
    return law.phase_model_updates();
  };
  EXPECT_EQ(updates(0.005), 0u);
  EXPECT_GE(updates(1.0), 5u);
}
