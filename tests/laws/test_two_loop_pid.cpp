#include <gtest/gtest.h>

#include <cmath>

#include "talus/gait/ankle_reference.hpp"
#include "talus/laws/two_loop_pid.hpp"

using namespace talus::laws;

namespace {
// Measurement on the reference with e1 = de1 = e2 = de2 = 0 (hand-derived from eq. 4.1-4.2):
// z_h = z_ref, z_t - z_h = m2 (g + z_ref'')/k, z_t' = z_ref' + m2 z_ref'''/k.
SeaMeasurement on_reference(const SeaModel& m, const HeelReference& r) {
  SeaMeasurement s;
  s.x2_m = r.z_m;
  s.v2_mps = r.dz_mps;
  s.x1_m = r.z_m + m.m2_kg * (m.g_mps2 + r.d2z_mps2) / m.k_npm;
  s.v1_mps = r.dz_mps + m.m2_kg * r.d3z_mps3 / m.k_npm;
  return s;
}
// Flat-output inverse dynamics of the two-mass chain: F = (m1+m2)(g + z'') + m1 m2/k z''''.
double feedforward_force(const SeaModel& m, const HeelReference& r) {
  return (m.m1_kg + m.m2_kg) * (m.g_mps2 + r.d2z_mps2) + m.m1_kg * m.m2_kg / m.k_npm * r.d4z_mps4;
}
}  // namespace

TEST(TwoLoopPid, GainsPlaceThePoles) {
  TwoLoopPidParams p;
  const auto g = design_two_loop_pid(p);
  // A + BK = [0 1; -a3 + k1, k2]: trace = sum of poles, det = product.
  EXPECT_NEAR(g.k2, -402.3, 1e-9);
  EXPECT_NEAR(-(-g.a3 + g.k1), 201.2 * 201.1, 1e-6);
  EXPECT_NEAR(g.k1, 52000.0 - 40461.32, 1e-6);
  EXPECT_NEAR(g.kp2_1, -1200.2 * 1200.1, 1e-6);
  EXPECT_NEAR(g.kp2_2, -2400.3, 1e-9);
}

TEST(TwoLoopPid, ZeroErrorGivesFeedForwardForce) {
  for (auto form : {PidForm::kConsistent, PidForm::kAppendixC}) {
    TwoLoopPidParams p;
    p.form = form;
    TwoLoopPid pid(p);
    for (double phase : {0.0, 0.2, 0.45, 0.63, 0.9}) {
      SeaLawInput in;
      in.ref = talus::gait::heel_reference(phase, 0.8);
      in.meas = on_reference(p.model, in.ref);
      in.dt_s = 1e-5;
      const auto out = pid.step(in);
      // Consistent form: exactly the inverse dynamics. Appendix C form: the printed prefactor
      // a1/a3 instead of 1/(a1 a3) scales everything by a1^2 = 1/m1^2 = 4.
      const double scale = form == PidForm::kConsistent ? 1.0 : 1.0 / (p.model.m1_kg * p.model.m1_kg);
      EXPECT_NEAR(out.force_n, scale * feedforward_force(p.model, in.ref), 1e-6) << phase;
      EXPECT_DOUBLE_EQ(out.heel_error_m, 0.0);
    }
  }
}

TEST(TwoLoopPid, AKnownHeelForceIsFedForwardExactly) {
  // With a known heel force f (eq. 4.2: z_h'' = a3 (z_t - z_h) - g + f) the spring carries m2 (g + z'' - f):
  // on that trajectory the errors are zero and F = (m1 + m2)(g + z'') - m2 f + m1 m2 / k (z'''' - f'').
  TwoLoopPidParams p;
  p.form = PidForm::kConsistent;
  TwoLoopPid pid(p);
  const SeaModel& m = p.model;
  for (double phase : {0.0, 0.2, 0.45, 0.63, 0.9}) {
    SeaLawInput in;
    in.ref = talus::gait::heel_reference(phase, 0.8);
    in.known = {-400.0 * std::sin(2 * M_PI * phase), -3000.0 * std::cos(2 * M_PI * phase), 2.0e4 * std::sin(phase)};
    in.meas = on_reference(m, in.ref);
    in.meas.x1_m -= m.m2_kg * in.known.f_mps2 / m.k_npm;
    in.meas.v1_mps -= m.m2_kg * in.known.df_mps3 / m.k_npm;
    in.dt_s = 1e-5;
    const auto out = pid.step(in);
    const double expected =
        feedforward_force(m, in.ref) - m.m2_kg * in.known.f_mps2 - m.m1_kg * m.m2_kg / m.k_npm * in.known.d2f_mps4;
    EXPECT_NEAR(out.force_n, expected, 1e-6) << phase;
    EXPECT_DOUBLE_EQ(out.heel_error_m, 0.0);
  }
}

TEST(TwoLoopPid, StaticHoldNeedsTheWeight) {
  // Resting on the reference with no motion: F = (m1 + m2) g = 9.81 N.
  TwoLoopPidParams p;
  p.form = PidForm::kConsistent;
  TwoLoopPid pid(p);
  SeaLawInput in;
  in.ref = HeelReference{0.01, 0, 0, 0, 0};
  in.meas = on_reference(p.model, in.ref);
  EXPECT_NEAR(pid.step(in).force_n, 9.81, 1e-9);
}

TEST(TwoLoopPid, HeelTooHighPushesForceDown) {
  TwoLoopPidParams p;
  TwoLoopPid pid(p);
  SeaLawInput in;
  in.ref = HeelReference{0.0, 0, 0, 0, 0};
  in.meas = on_reference(p.model, in.ref);
  const double f0 = pid.step(in).force_n;
  in.meas.x2_m += 1e-3;
  in.meas.x1_m += 1e-3;
  EXPECT_LT(pid.step(in).force_n, f0);
}

TEST(TwoLoopPid, AntiWindupHoldsIntegratorUnderSaturation) {
  TwoLoopPidParams p;
  p.integral = IntegralSource::kIntegrator;
  TwoLoopPid pid(p);
  SeaLawInput in;
  in.ref = HeelReference{0.0, 0, 0, 0, 0};
  in.meas = on_reference(p.model, in.ref);
  in.meas.x2_m = 0.005;  // heel 5 mm too high -> integrand e1 > 0 pushes F negative
  in.meas.x1_m = 0.005 + p.model.m2_kg * p.model.g_mps2 / p.model.k_npm;
  in.dt_s = 1e-3;

  // Saturated at the negative limit: integrating e1 > 0 would push deeper -> hold.
  in.actuator = ActuatorFeedback{true, -427.0};
  for (int i = 0; i < 100; ++i) pid.step(in);
  EXPECT_DOUBLE_EQ(pid.state().int_e1_ms, 0.0);
  EXPECT_TRUE(pid.state().frozen);

  // Saturated on the other side: integration helps leave saturation -> allowed.
  in.actuator = ActuatorFeedback{true, +427.0};
  pid.step(in);
  EXPECT_NEAR(pid.state().int_e1_ms, 0.005 * 1e-3, 1e-15);

  // Not saturated: integrates, and is bounded by the clamp.
  in.actuator = ActuatorFeedback{};
  for (int i = 0; i < 100000; ++i) pid.step(in);
  EXPECT_DOUBLE_EQ(pid.state().int_e1_ms, p.int_e1_limit_ms);
  EXPECT_FALSE(pid.state().frozen);
}

TEST(TwoLoopPid, IntegratorsHeldForTheStartHoldAfterEveryReset) {
  // Bumpless start: the arming transient is not integrated (integrator_start_hold_s), after every
  // reset(); 0 (the thesis) integrates from the first tick.
  TwoLoopPidParams p;
  p.integral = IntegralSource::kIntegrator;
  p.integrator_start_hold_s = 0.3;
  TwoLoopPid pid(p);
  SeaLawInput in;
  in.ref = HeelReference{0.0, 0, 0, 0, 0};
  in.meas = on_reference(p.model, in.ref);
  in.meas.x2_m = 0.005;
  in.meas.x1_m = 0.005 + p.model.m2_kg * p.model.g_mps2 / p.model.k_npm;
  in.dt_s = 1e-3;
  for (int round = 0; round < 2; ++round) {
    for (int i = 0; i < 299; ++i) pid.step(in);
    EXPECT_EQ(pid.state().int_e1_ms, 0.0) << "held for 0.3 s, round " << round;
    EXPECT_TRUE(pid.state().frozen);
    for (int i = 0; i < 11; ++i) pid.step(in);
    EXPECT_GT(pid.state().int_e1_ms, 0.0) << "integrating after 0.3 s, round " << round;
    EXPECT_FALSE(pid.state().frozen);
    pid.reset();  // an arming
  }
  p.integrator_start_hold_s = 0.0;
  TwoLoopPid thesis(p);
  thesis.step(in);
  EXPECT_NEAR(thesis.state().int_e1_ms, 0.005 * 1e-3, 1e-15);
}

TEST(TwoLoopPid, AppendixCFormIsStateless) {
  // The printed "integral" is the one-step-ahead error: no state accumulates.
  TwoLoopPid pid{TwoLoopPidParams{}};
  SeaLawInput in;
  in.meas.x2_m = 0.01;
  const double f1 = pid.step(in).force_n;
  const double f2 = pid.step(in).force_n;
  EXPECT_DOUBLE_EQ(f1, f2);
  EXPECT_DOUBLE_EQ(pid.state().int_e1_ms, 0.0);
}

// Closed loop on eq. 4.1-4.2 (semi-implicit Euler as Appendix C lines 224-229), no disturbance:
// both forms track the reference to well below a millimetre after the start transient.
TEST(TwoLoopPid, TracksReferenceOnNominalPlant) {
  for (auto form : {PidForm::kConsistent, PidForm::kAppendixC}) {
    TwoLoopPidParams p;
    p.form = form;
    TwoLoopPid pid(p);
    const double dt = 1e-5, period = 1.0;
    const auto& m = p.model;
    SeaLawInput in;
    in.dt_s = dt;
    in.meas = on_reference(m, talus::gait::heel_reference(0.0, period));
    double max_err = 0;
    for (int i = 0; i < 100000; ++i) {
      const double t = i * dt;
      in.ref = talus::gait::heel_reference(t / period, period);
      const double f = pid.step(in).force_n;
      auto& s = in.meas;
      const double a1 = -m.g_mps2 - m.k_npm / m.m1_kg * (s.x1_m - s.x2_m) + f / m.m1_kg;
      s.v1_mps += a1 * dt;
      s.x1_m += s.v1_mps * dt;
      const double a2 = m.k_npm / m.m2_kg * (s.x1_m - s.x2_m) - m.g_mps2;
      s.v2_mps += a2 * dt;
      s.x2_m += s.v2_mps * dt;
      max_err = std::max(max_err, std::abs(s.x2_m - in.ref.z_m));
    }
    EXPECT_LT(max_err, 5e-4) << static_cast<int>(form);
  }
}

// Position step on the nominal plant (no disturbance): both forms settle; no slow unstable mode.
// (A "consistent" form that only fixed the prefactor and the K-sign but still differentiated the
// one-step-ahead term as an integral had a growing ~1.3 Hz oscillation; this guards against it.)
TEST(TwoLoopPid, StepSettlesOnNominalPlant) {
  for (auto form : {PidForm::kConsistent, PidForm::kAppendixC}) {
    TwoLoopPidParams p;
    p.form = form;
    TwoLoopPid pid(p);
    const auto& m = p.model;
    const double dt = 1e-5;
    SeaLawInput in;
    in.dt_s = dt;
    in.ref = HeelReference{0.0, 0, 0, 0, 0};
    in.meas = on_reference(m, in.ref);
    in.ref.z_m = 0.02;
    double last_outside = 0.0;
    for (int i = 0; i < 300000; ++i) {
      const double f = pid.step(in).force_n;
      auto& s = in.meas;
      s.v1_mps += (-m.g_mps2 - m.k_npm / m.m1_kg * (s.x1_m - s.x2_m) + f / m.m1_kg) * dt;
      s.x1_m += s.v1_mps * dt;
      s.v2_mps += (m.k_npm / m.m2_kg * (s.x1_m - s.x2_m) - m.g_mps2) * dt;
      s.x2_m += s.v2_mps * dt;
      if (std::abs(s.x2_m - 0.02) > 0.001) last_outside = i * dt;
    }
    EXPECT_LT(last_outside, 0.3) << static_cast<int>(form);
    EXPECT_NEAR(in.meas.x2_m, 0.02, 1e-4) << static_cast<int>(form);
  }
}
