// Design-time gains, hand-derived force values, the Lyapunov decrease of the re-derived law,
// the start-up blend and the fault flag.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "talus/adaptive/backstepping_law.hpp"
#include "thesis_harness.hpp"

using namespace talus::adaptive;
using namespace talus::adaptive::harness;

TEST(Gains, PolePlacementGivesHurwitzAPlusBK) {
  const PlantModel pm;
  for (const AdaptiveLawParams& p : {thesis_params(1), recommended_params(1)}) {
    AdaptiveBacksteppingLaw law(p);
    Eigen::EigenSolver<Eigen::Matrix2d> es(law.Ac(), false);
    for (int i = 0; i < 2; ++i) {
      EXPECT_LT(es.eigenvalues()(i).real(), 0.0);
      const double want = p.gains.x_poles_radps[i];
      const double got0 = es.eigenvalues()(0).real(), got1 = es.eigenvalues()(1).real();
      EXPECT_LT(std::min(std::abs(got0 - want), std::abs(got1 - want)), 1e-6 * std::abs(want));
    }
  }
  // The printed code: K_p = place(A, B, poles) is for A - B K_p; forming A + B K_p (as App. C
  // line 19 and eq. 4.16 do) is unstable.
  AdaptiveBacksteppingLaw law(thesis_params(1));
  const Eigen::RowVector2d K_matlab = -law.K();
  Eigen::Matrix2d A;
  A << 0, 1, -pm.a3(), 0;
  const Eigen::Matrix2d wrong = A + Eigen::Vector2d(0, 1) * K_matlab;
  EXPECT_GT(max_real_eigenvalue(wrong), 100.0);
  EXPECT_NEAR(K_matlab(0), 850.9 * 850.5 - pm.a3(), 1e-6);  // what MATLAB place() prints
  EXPECT_NEAR(K_matlab(1), 850.9 + 850.5, 1e-9);
}

TEST(Gains, LyapunovSolutionIsPositiveDefiniteWithSmallResidual) {
  for (const AdaptiveLawParams& p : {thesis_params(1), recommended_params(2)}) {
    AdaptiveBacksteppingLaw law(p);
    const Eigen::Matrix2d& P = law.P();
    const Eigen::Matrix2d res =
        law.Ac().transpose() * P + P * law.Ac() + p.gains.lyapunov_q * Eigen::Matrix2d::Identity();
    EXPECT_LT(res.norm(), 1e-9 * (1.0 + (law.Ac().transpose() * P).norm()));
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(P);
    EXPECT_GT(es.eigenvalues()(0), 0.0);
    EXPECT_NEAR(P(0, 1), P(1, 0), 1e-12 * P.norm());
  }
}

TEST(Law, ZeroErrorZeroEstimateGivesModelInverseForce) {
  // Plant exactly on the reference (x = e_2 = e_3 = 0), theta_hat = 0, zeta = 0:
  // z_t = r + (g + r'')/a3 and F = m1 (r'' + r''''/a3 + g) + m2 (g + r''), the inverse of eq. 4.1-4.2 with d = 0.
  const HeelReference r{0.012, 0.05, -0.3, 2.0, -40.0};
  for (AdaptiveLawParams p : {thesis_params(1), recommended_params(1), recommended_params(3)}) {
    p.gains.gamma = 0.0;
    p.blend_time_s = 0.0;
    const PlantModel& pm = p.plant;
    AdaptiveBacksteppingLaw law(p);
    const double a3 = pm.a3(), g = pm.g_mps2;
    const SeaMeasurement m{r.z_m + (g + r.d2z_mps2) / a3, r.dz_mps + r.d3z_mps3 / a3, r.z_m, r.dz_mps};
    const AdaptiveLawOutput o = law.step(m, r);
    ASSERT_FALSE(o.fault);
    const double want = pm.m1_kg * (r.d2z_mps2 + r.d4z_mps4 / a3 + g) + pm.m2_kg * (g + r.d2z_mps2);
    EXPECT_NEAR(o.force_n, want, 1e-6 * std::abs(want));
    EXPECT_NEAR(o.e2, 0.0, 1e-9);
    EXPECT_NEAR(o.e3, 0.0, 1e-6);
    EXPECT_EQ(o.d_hat_n, 0.0);
  }
}

TEST(Law, StaticHoldWithKnownConstantDisturbanceEstimate) {
  // theta_hat and zeta chosen so that theta_hat^T zeta = a4 * d_hat with Xi = G zeta + l s = 0
  // (zeta = -G^-1 l s, a steady observer state), at rest on a constant reference: the force is the
  // static balance F = (m1 + m2) g - d_hat and z_t sits where the spring carries m2 g - d_hat.
  AdaptiveLawParams p = recommended_params(1);
  p.gains.gamma = 0.0;
  p.blend_time_s = 0.0;
  const PlantModel& pm = p.plant;
  const ObserverPair pr = design_observer(p.observer);
  const VecN th = theta_for_frequencies(pr, {2 * M_PI});
  const double d_hat = -400.0;
  // zeta = -G^-1 l * s with th^T zeta = s  =>  s scales out: zeta = u * s / (th^T u), u = -G^-1 l
  const Eigen::VectorXd u = -Eigen::MatrixXd(pr.G).fullPivLu().solve(Eigen::VectorXd(pr.l));
  const double s = pm.a4() * d_hat;
  const Eigen::VectorXd z0 = u * (s / Eigen::VectorXd(th).dot(u));
  p.theta0.assign(th.data(), th.data() + th.size());
  p.zeta0.assign(z0.data(), z0.data() + z0.size());
  AdaptiveBacksteppingLaw law(p);
  const HeelReference r{0.02, 0, 0, 0, 0};
  const double defl = (pm.g_mps2 - s) / pm.a3();
  const AdaptiveLawOutput o = law.step(SeaMeasurement{r.z_m + defl, 0.0, r.z_m, 0.0}, r);
  ASSERT_FALSE(o.fault);
  EXPECT_NEAR(o.d_hat_n, d_hat, 1e-9 * std::abs(d_hat));
  EXPECT_NEAR(o.force_n, (pm.m1_kg + pm.m2_kg) * pm.g_mps2 - d_hat, 1e-6 * std::abs(d_hat));
}

TEST(Law, LyapunovFunctionDecreasesForInClassDisturbance) {
  // d = c + g sin(w t + phi) exactly representable (q = 1) and zeta(0) = tau(0) so delta = 0:
  // eq. 4.19 without the delta term must be non-increasing along the closed loop (the proof of
  // Theorem 4.2 for the re-derived law), with adaptation on.
  for (int q : {1, 2}) {
    AdaptiveLawParams p = recommended_params(q);
    p.blend_time_s = 0.0;
    p.gains.gamma = 1e-11;
    const PlantModel& pm = p.plant;
    const ObserverPair pr = design_observer(p.observer);
    std::vector<double> w{2 * M_PI};
    if (q == 2) w.push_back(5 * M_PI);
    const auto d = harness::start_observer_on_disturbance(p, pr, w);
    const VecN theta = theta_for_frequencies(pr, w);

    AdaptiveBacksteppingLaw law(p);
    const double dt = p.dt_s;
    PlantState x{0.004, 0.0, 0.0, 0.0};  // off the reference
    double V0 = -1, Vprev = -1, Verr0 = -1, worst_rise = 0, sum_rise = 0, Verr_end = 0;
    for (long i = 0; i < 40000; ++i) {  // 0.4 s
      const double t = i * dt;
      const HeelReference r = thesis_reference(t, 1.0);
      const VecN th_before = law.theta_hat();
      const AdaptiveLawOutput o = law.step(SeaMeasurement{x.z1, x.v1, x.z2, x.v2}, r);
      ASSERT_FALSE(o.fault);
      const Eigen::Vector2d xe(o.e1_m, o.e1dot_mps);
      const VecN tt = theta - th_before;
      const double Verr = 0.5 * xe.dot(law.P() * xe) + 0.5 * o.e2 * o.e2 + 0.5 * o.e3 * o.e3;
      const double V = Verr + 0.5 * tt.squaredNorm() / p.gains.gamma;
      if (V0 < 0) {
        V0 = V;
        Verr0 = Verr;
      }
      if (Vprev >= 0) {
        worst_rise = std::max(worst_rise, V - Vprev);
        sum_rise += std::max(0.0, V - Vprev);
      }
      Vprev = V;
      Verr_end = Verr;
      x = rk4_step(pm, x, o.force_n, t, dt, d);
    }
    // V is dominated by the parameter term; judge rises against the error energy. Single-step rises
    // of O((c_3 dt)^2) ~ 1e-4 of it are the explicit time discretisation, not the law.
    EXPECT_LT(worst_rise, 1e-3 * Verr0) << "q=" << q;
    EXPECT_LT(sum_rise, 0.01 * (V0 - Vprev)) << "q=" << q;
    EXPECT_GT(V0 - Vprev, 0.5 * Verr0) << "q=" << q;
    EXPECT_LT(Verr_end, 1e-3 * Verr0) << "q=" << q;
  }
}

TEST(Blend, SmoothstepDerivativesMatchFiniteDifferences) {
  const double h = 1e-6;
  for (double tau : {0.1, 0.37, 0.5, 0.81}) {
    double a[5], b[5], c[5];
    smoothstep9(tau - h, a);
    smoothstep9(tau, b);
    smoothstep9(tau + h, c);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR((c[k] - a[k]) / (2 * h), b[k + 1], 1e-5 * (1 + std::abs(b[k + 1]))) << k;
  }
  double o[5];
  smoothstep9(0.0, o);
  EXPECT_EQ(o[0], 0.0);
  smoothstep9(1.0, o);
  EXPECT_EQ(o[0], 1.0);
}

TEST(Blend, BlendedReferenceStartsAtMeasuredStateAndEndsOnTarget) {
  ReferenceBlend b;
  const StartState s0{0.01, -0.2, -9.81, 3.0};
  b.start(s0, 0.2);
  // a consistent polynomial target r(t) = 0.03 + 0.1 t - 0.5 t^2 + 5/6 t^3 + 50/24 t^4
  auto target = [](double t) {
    return HeelReference{0.03 + 0.1 * t - 0.5 * t * t + 5.0 / 6 * t * t * t + 50.0 / 24 * t * t * t * t,
                         0.1 - t + 2.5 * t * t + 50.0 / 6 * t * t * t, -1.0 + 5.0 * t + 25.0 * t * t, 5.0 + 50.0 * t,
                         50.0};
  };
  const HeelReference r0 = b.apply(target(0.0), 0.0);
  EXPECT_NEAR(r0.z_m, s0.z_m, 1e-15);
  EXPECT_NEAR(r0.dz_mps, s0.v_mps, 1e-12);
  EXPECT_NEAR(r0.d2z_mps2, s0.a_mps2, 1e-9);
  EXPECT_NEAR(r0.d3z_mps3, s0.j_mps3, 1e-6);
  const HeelReference r1 = b.apply(target(0.2), 0.2);
  EXPECT_EQ(r1.z_m, target(0.2).z_m);
  EXPECT_EQ(r1.d4z_mps4, target(0.2).d4z_mps4);
  const double h = 1e-6;
  for (double t : {0.003, 0.02, 0.11}) {
    const HeelReference a = b.apply(target(t - h), t - h), c = b.apply(target(t + h), t + h), m = b.apply(target(t), t);
    EXPECT_NEAR((c.z_m - a.z_m) / (2 * h), m.dz_mps, 1e-6 * (1 + std::abs(m.dz_mps))) << t;
    EXPECT_NEAR((c.dz_mps - a.dz_mps) / (2 * h), m.d2z_mps2, 1e-5 * (1 + std::abs(m.d2z_mps2))) << t;
    EXPECT_NEAR((c.d2z_mps2 - a.d2z_mps2) / (2 * h), m.d3z_mps3, 1e-4 * (1 + std::abs(m.d3z_mps3))) << t;
    EXPECT_NEAR((c.d3z_mps3 - a.d3z_mps3) / (2 * h), m.d4z_mps4, 1e-3 * (1 + std::abs(m.d4z_mps4))) << t;
  }
}

TEST(Faults, NonFiniteInputLatchesZeroForceUntilReset) {
  AdaptiveBacksteppingLaw law(recommended_params(1));
  const HeelReference r{};
  SeaMeasurement m{};
  EXPECT_FALSE(law.step(m, r).fault);
  m.v2_mps = std::nan("");
  const AdaptiveLawOutput o = law.step(m, r);
  EXPECT_TRUE(o.fault);
  EXPECT_EQ(o.reason, AdaptiveFault::NonFiniteInput);
  EXPECT_EQ(o.force_n, 0.0);
  m.v2_mps = 0.0;
  EXPECT_TRUE(law.step(m, r).fault);  // latched
  EXPECT_STRNE(to_string(o.reason), "none");
  law.reset();
  EXPECT_FALSE(law.step(m, r).fault);
}

TEST(Faults, AdaptationBlowUpIsReportedNotOutput) {
  // A far too large adaptation gain makes the estimator diverge: the law must flag it and
  // command zero force, never NaN or a 1e10 N command.
  AdaptiveLawParams p = recommended_params(1);
  p.gains.gamma = 1e-5;
  AdaptiveBacksteppingLaw law(p);
  Scenario sc;
  sc.cycles = 1;
  const Metrics m = run_closed_loop(law, sc);
  EXPECT_TRUE(m.faulted);
  EXPECT_TRUE(m.reason == AdaptiveFault::ForceOutOfRange || m.reason == AdaptiveFault::EstimateBlowUp ||
              m.reason == AdaptiveFault::NonFiniteState);
  EXPECT_LE(m.f_max_n, p.force_fault_n);
  const AdaptiveLawOutput o = law.step(SeaMeasurement{}, HeelReference{});
  EXPECT_TRUE(o.fault);
  EXPECT_EQ(o.force_n, 0.0);
}

TEST(Faults, InvalidConfigurationThrows) {
  AdaptiveLawParams p = recommended_params(1);
  p.gains.x_poles_radps = {100.0, -100.0};
  EXPECT_THROW(AdaptiveBacksteppingLaw{p}, std::invalid_argument);
  p = recommended_params(1);
  p.gains.gamma = -1.0;
  EXPECT_THROW(AdaptiveBacksteppingLaw{p}, std::invalid_argument);
  p = recommended_params(1);
  p.theta0 = {1.0};
  EXPECT_THROW(AdaptiveBacksteppingLaw{p}, std::invalid_argument);
}
