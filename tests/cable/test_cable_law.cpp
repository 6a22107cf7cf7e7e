// talus_cable_law: IFAC 2024 switched kinematic / indirect-force law, piece by piece.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "alloc_counter.hpp"
#include "talus/cable_law/gain_conditions.hpp"
#include "talus/cable_law/sublaws.hpp"
#include "talus/cable_law/switched_cable_law.hpp"
#include "talus/cable_law/switching.hpp"

using namespace talus::cable_law;

namespace {
bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
}  // namespace

// ------------------------------------------------------------------ eq. 4-6 switching
TEST(Switching, HeelThresholdHasHysteresis) {
  const SwitchingParams p;  // heel on 1.0 V, off 0.7 V
  SwitchingState s;
  s = update_switching(p, s, 0.9, 0.0);
  EXPECT_FALSE(s.heel_contact);  // between the thresholds from below: still off
  s = update_switching(p, s, 1.0, 0.0);
  EXPECT_TRUE(s.heel_contact);  // x1 >= x_lower
  EXPECT_TRUE(s.heel_strike);
  s = update_switching(p, s, 0.8, 0.0);
  EXPECT_TRUE(s.heel_contact);  // between the thresholds from above: still on
  EXPECT_FALSE(s.heel_strike);
  s = update_switching(p, s, 0.7, 0.0);
  EXPECT_TRUE(s.heel_contact);  // off only strictly below heel_off_v
  s = update_switching(p, s, 0.69, 0.0);
  EXPECT_FALSE(s.heel_contact);
}

TEST(Switching, ToeThresholdHasHysteresisAndSetsAreDisjoint) {
  const SwitchingParams p;  // toe on > 2.6 V, off <= 2.2 V
  SwitchingState s;
  s = update_switching(p, s, 2.0, 2.0);
  EXPECT_TRUE(s.sigma_m);
  EXPECT_FALSE(s.sigma_p);
  s = update_switching(p, s, 2.0, 2.6);
  EXPECT_TRUE(s.sigma_m);  // strict ">" of eq. 5
  s = update_switching(p, s, 2.0, 2.61);
  EXPECT_TRUE(s.sigma_p);
  EXPECT_FALSE(s.sigma_m);
  s = update_switching(p, s, 2.0, 2.3);
  EXPECT_TRUE(s.sigma_p);  // hysteresis keeps the toe loaded
  s = update_switching(p, s, 2.0, 2.2);
  EXPECT_TRUE(s.sigma_m);  // "<= x_upper" of eq. 6
  s = update_switching(p, s, 0.1, 3.0);
  EXPECT_FALSE(s.sigma_p);  // heel off: neither (push-off / swing)
  EXPECT_FALSE(s.sigma_m);
}

TEST(Switching, NoiseAtAThresholdDoesNotChatter) {
  const SwitchingParams p;
  SwitchingState s;
  int toggles = 0;
  bool last = false;
  // +-0.1 V of noise around the heel "on" threshold: one switch, then it stays on.
  for (int k = 0; k < 1000; ++k) {
    const double v = p.heel_on_v + 0.1 * std::sin(1.3 * k) * std::cos(0.7 * k);
    s = update_switching(p, s, v, 0.0);
    if (s.heel_contact != last) ++toggles;
    last = s.heel_contact;
    ASSERT_FALSE(s.sigma_p && s.sigma_m);
  }
  EXPECT_EQ(toggles, 1);
  // Without hysteresis the same signal would switch hundreds of times.
  SwitchingParams none = p;
  none.heel_off_v = none.heel_on_v;
  s = SwitchingState{};
  toggles = 0;
  last = false;
  for (int k = 0; k < 1000; ++k) {
    s = update_switching(none, s, p.heel_on_v + 0.1 * std::sin(1.3 * k) * std::cos(0.7 * k), 0.0);
    if (s.heel_contact != last) ++toggles;
    last = s.heel_contact;
  }
  EXPECT_GT(toggles, 100);
}

// ------------------------------------------------------------------ Theorems 1-2
TEST(GainConditions, DefaultsSatisfyTheoremsOneAndTwo) {
  const SwitchedCableParams p;
  const GainCheck g = check_gain_conditions(p);
  EXPECT_TRUE(g.ok) << g.message;
  EXPECT_TRUE(g.message.empty());
  EXPECT_GT(g.theorem1_margin, 0.0);
  EXPECT_GT(g.theorem1_rate_per_s, 0.0);
  EXPECT_GT(g.theorem2_rate_per_s, 0.0);
}

TEST(GainConditions, Theorem1RejectsSmallSlidingGain) {
  SwitchedCableParams p;
  p.perturbation.k2_a = 1.0;  // < xi_d / c_e = 12 / 1.4
  const GainCheck g = check_gain_conditions(p);
  EXPECT_FALSE(g.ok);
  EXPECT_TRUE(contains(g.message, "Theorem 1 (eq. 26): k2 >= xi_d / c_e violated: k2 = 1 A < 12 / 1.4 = 8.57143 A"))
      << g.message;
}

TEST(GainConditions, Theorem1RejectsTooLittleNonlinearDamping) {
  SwitchedCableParams p;
  p.perturbation.k3 = 0.01;  // 1 / (2 k3 c_e) = 35.7 > delta
  const GainCheck g = check_gain_conditions(p);
  EXPECT_FALSE(g.ok);
  EXPECT_TRUE(contains(g.message, "delta = min{alpha, k1 c_e} > 1 / (2 k3 c_e) violated")) << g.message;
  EXPECT_TRUE(contains(g.message, "= 2.1 <= 1 / (2 * 0.01 * 1.4) = 35.7143")) << g.message;
  EXPECT_LT(g.theorem1_margin, 0.0);
}

TEST(GainConditions, Theorem2RejectsSmallK5AndK6) {
  SwitchedCableParams p;
  p.tensioning.k5_a = 0.5;
  p.tensioning.k6_a_per_rad = 0.001;
  const GainCheck g = check_gain_conditions(p);
  EXPECT_FALSE(g.ok);
  EXPECT_TRUE(
      contains(g.message, "Theorem 2 (eq. 34): k5 >= rho1 / c_e violated: k5 = 0.5 A < 0.14 / 0.036 = 3.88889 A"))
      << g.message;
  EXPECT_TRUE(contains(g.message, "Theorem 2 (eq. 34): k6 >= rho2 / c_e violated: k6 = 0.001 <")) << g.message;
}

TEST(GainConditions, RejectsNonPassiveAdmittanceBadHysteresisAndNonPositiveGains) {
  SwitchedCableParams p;
  p.tensioning.admittance_damping = 0.0;
  p.switching.toe_off_v = 3.0;  // above toe_on_v
  p.perturbation.alpha_per_s = -1.0;
  p.tensioning.k4_as_per_rad = 0.0;
  const GainCheck g = check_gain_conditions(p);
  EXPECT_FALSE(g.ok);
  EXPECT_TRUE(contains(g.message, "eq. 19: tensioning.admittance_damping (B_d) must be > 0")) << g.message;
  EXPECT_TRUE(contains(g.message, "toe_off_v (3 V) must be <= toe_on_v (2.6 V)")) << g.message;
  EXPECT_TRUE(contains(g.message, "Theorem 1: perturbation.alpha_per_s (alpha) must be > 0 (is -1)")) << g.message;
  EXPECT_TRUE(contains(g.message, "Theorem 2: tensioning.k4_as_per_rad (k4) must be > 0 (is 0)")) << g.message;
}

// ------------------------------------------------------------------ sub-laws
TEST(SubLaws, SignumWithAndWithoutBoundaryLayer) {
  EXPECT_EQ(signum(0.3, 0.0), 1.0);
  EXPECT_EQ(signum(-0.3, 0.0), -1.0);
  EXPECT_EQ(signum(0.0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(signum(0.3, 0.6), 0.5);
  EXPECT_DOUBLE_EQ(signum(-5.0, 0.6), -1.0);
}

TEST(SubLaws, PerturbationLawIsEquation15) {
  PerturbationParams p;
  p.boundary_layer_radps = 0.0;
  const AngleTrajectory d{0.10, 0.5, 0.0};
  const auto t = perturbation_control(p, d, 0.08, 0.2);
  const double e = 0.02, edot = 0.3, r = edot + p.alpha_per_s * e;
  const double z = std::hypot(e, r), rho = p.rho0 + p.rho1 * z;
  EXPECT_DOUBLE_EQ(t.e_rad, e);
  EXPECT_DOUBLE_EQ(t.r_radps, r);
  EXPECT_NEAR(t.u_e_a, p.k1_as_per_rad * r + p.k2_a + p.k3 * rho * rho * r, 1e-12);
}

TEST(SubLaws, TensioningLawIsEquation23) {
  TensioningParams p;
  p.boundary_layer_radps = 0.0;
  const auto t = tensioning_control(p, 1.0, 5.0, 0.9, 2.0);
  const double eta = 0.1, nu = 3.0 + p.alpha_m_per_s * eta, psi = std::hypot(eta, nu);
  EXPECT_NEAR(t.nu_radps, nu, 1e-12);
  EXPECT_NEAR(t.u_m_a, p.k4_as_per_rad * nu + (p.k5_a + p.k6_a_per_rad * psi), 1e-12);
}

TEST(SubLaws, RaisedCosineBumpAndOnsetBlend) {
  PerturbationParams p;
  const AngleTrajectory h{0.1, 1.0, 2.0};
  // Continuity at onset: q_d(0) = q_h + offset, the offset fades out with zero slope.
  const auto d0 = perturbation_reference(p, h, 0.0, 0.02);
  EXPECT_NEAR(d0.q_rad, 0.12, 1e-12);
  EXPECT_NEAR(d0.qd_radps, 1.0, 1e-12);
  const auto d1 = perturbation_reference(p, h, p.onset_blend_s + 1e-9, 0.02);
  const auto b1 = raised_cosine_bump(p.bump_amplitude_rad, p.bump_delay_s, p.bump_duration_s, p.onset_blend_s + 1e-9);
  EXPECT_NEAR(d1.q_rad, 0.1 + b1.q_rad, 1e-9);
  // Bump: zero outside, peak amplitude at mid-duration, C1 at both ends.
  const auto mid = raised_cosine_bump(0.07, 0.02, 0.2, 0.12);
  EXPECT_NEAR(mid.q_rad, 0.07, 1e-12);
  EXPECT_NEAR(mid.qd_radps, 0.0, 1e-12);
  EXPECT_EQ(raised_cosine_bump(0.07, 0.02, 0.2, 0.01).q_rad, 0.0);
  EXPECT_EQ(raised_cosine_bump(0.07, 0.02, 0.2, 0.23).q_rad, 0.0);
  EXPECT_NEAR(raised_cosine_bump(0.07, 0.02, 0.2, 0.02 + 1e-7).qd_radps, 0.0, 1e-5);
}

TEST(SubLaws, AdmittanceSettlesToForceOverStiffness) {
  TensioningParams p;
  AdmittanceState s;
  for (int k = 0; k < 20000; ++k) s = admittance_step(p, s, 30.0, 25.0, 0.001);  // T_d - T_m = 5 N held
  EXPECT_NEAR(s.theta_rad, 5.0 / p.admittance_stiffness, 1e-6);
  EXPECT_NEAR(s.omega_radps, 0.0, 1e-9);
  // Saturation beta_1.
  AdmittanceState a;
  for (int k = 0; k < 20000; ++k) a = admittance_step(p, a, 500.0, 0.0, 0.001);
  EXPECT_NEAR(a.theta_rad, p.admittance_saturation_n / p.admittance_stiffness, 1e-6);
}

// ------------------------------------------------------------------ whole law
namespace {
CableLawInput stance_input(double t, double heel_v, double toe_v) {
  CableLawInput in;
  in.time_s = t;
  in.heel_fsr_v = heel_v;
  in.toe_fsr_v = toe_v;
  in.cable_tension_n = 20.0;
  return in;
}
}  // namespace

TEST(SwitchedCableLaw, SelectsSubLawFromSwitchingSignals) {
  SwitchedCableLaw law{SwitchedCableParams{}};
  EXPECT_EQ(law.step(stance_input(0.000, 0.0, 0.0)).sublaw, SubLaw::Swing);
  EXPECT_EQ(law.step(stance_input(0.001, 2.0, 0.5)).sublaw, SubLaw::Tensioning);
  EXPECT_EQ(law.state().tracked, Tracked::CableTension);
  EXPECT_EQ(law.step(stance_input(0.002, 2.0, 3.0)).sublaw, SubLaw::Perturbation);
  EXPECT_EQ(law.state().tracked, Tracked::AnkleAngle);
  EXPECT_EQ(law.step(stance_input(0.003, 0.2, 3.0)).sublaw, SubLaw::Swing);
  EXPECT_EQ(law.state().phase.stride_count, 1u);
}

TEST(SwitchedCableLaw, SaturatesCurrentAndReportsTorques) {
  SwitchedCableParams p;
  SwitchedCableLaw law{p};
  law.step(stance_input(0.0, 2.0, 0.5));
  CableLawInput in = stance_input(0.001, 2.0, 0.5);
  in.motor_angle_rad = -200.0;  // huge motor position error -> u_m far above the limit
  const auto o = law.step(in);
  EXPECT_TRUE(o.saturated);
  EXPECT_DOUBLE_EQ(o.motor_current_a, p.actuator.current_limit_a);
  EXPECT_GT(law.state().current_unsaturated_a, p.actuator.current_limit_a);
  const auto& a = p.actuator;
  EXPECT_DOUBLE_EQ(o.motor_torque_nm, a.torque_constant_nm_per_a * o.motor_current_a);
  EXPECT_DOUBLE_EQ(o.gearhead_torque_nm, o.motor_torque_nm * a.gear_ratio * a.gear_efficiency);
  EXPECT_NEAR(o.ankle_torque_nm, ankle_effectiveness_nm_per_a(a) * o.motor_current_a, 1e-12);
}

TEST(SwitchedCableLaw, SoftwareStopLatchesZeroCurrent) {
  SwitchedCableParams p;
  SwitchedCableLaw law{p};
  CableLawInput in = stance_input(0.0, 2.0, 3.0);
  in.ankle_angle_rad = 0.5;  // beyond +25 deg
  auto o = law.step(in);
  EXPECT_TRUE(o.fault);
  EXPECT_EQ(o.motor_current_a, 0.0);
  EXPECT_EQ(o.sublaw, SubLaw::None);
  EXPECT_TRUE(contains(law.state().fault_reason, "ankle angle 0.500 rad outside")) << law.state().fault_reason;
  in.ankle_angle_rad = 0.0;
  in.time_s = 0.001;
  o = law.step(in);
  EXPECT_TRUE(o.fault);  // latched
  EXPECT_EQ(o.motor_current_a, 0.0);
  CableLawInput bad = stance_input(0.002, 2.0, 3.0);
  bad.cable_tension_n = std::nan("");
  SwitchedCableLaw law2{p};
  EXPECT_TRUE(law2.step(bad).fault);
}

TEST(SwitchedCableLaw, PhaseEstimateLearnsStridePeriodAndToeLandmark) {
  SwitchedCableParams p;
  SwitchedCableLaw law{p};
  const double T = 1.2;
  for (int stride = 0; stride < 9; ++stride) {
    const double t0 = stride * T;
    for (int k = 0; k < 1200; ++k) {
      const double t = t0 + k * 0.001;
      const double ph = k * 0.001 / T;
      const double heel = ph < 0.35 ? 2.0 : 0.0;
      const double toe = (ph > 0.15 && ph < 0.6) ? 3.0 : 0.0;
      law.step(stance_input(t, heel, toe));
    }
  }
  EXPECT_NEAR(law.state().phase.stride_period_s, T, 0.01);
  EXPECT_NEAR(law.state().phase.toe_load_phase, 0.15, 0.005);
}

TEST(SwitchedCableLaw, StepDoesNotAllocate) {
  SwitchedCableLaw law{SwitchedCableParams{}};
  law.step(stance_input(0.0, 0.0, 0.0));
  talus::test::alloc_count_begin();
  for (int k = 1; k < 5000; ++k) {
    const double ph = std::fmod(k * 0.001, 1.1) / 1.1;
    CableLawInput in = stance_input(k * 0.001, ph < 0.35 ? 2.0 : 0.0, (ph > 0.12 && ph < 0.6) ? 3.0 : 0.0);
    in.ankle_angle_rad = 0.1 * std::sin(6.0 * ph);
    in.motor_angle_rad = 4.0 * std::sin(6.0 * ph);
    law.step(in);
  }
  EXPECT_EQ(talus::test::alloc_count_end(), 0u);
}
