// Core physics of the SEA plant: thesis eq. 4.1-4.2 signs and units, integrator quality,
// end stops. Most tests use the `thesis` preset (all layers off).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "talus/sim/sea_plant.hpp"

using namespace talus::sim;

namespace {
constexpr double kPi = 3.14159265358979323846;

SeaPlantParams thesis() { return sea_thesis_preset().plant; }

double weight_n(const SeaPlantParams& p) { return (p.transmission_mass_kg + p.heel_mass_kg) * p.gravity_mps2; }
}  // namespace

TEST(SeaPlant, ThesisPresetValues) {
  const auto p = thesis();
  EXPECT_DOUBLE_EQ(p.transmission_mass_kg, 0.5);
  EXPECT_DOUBLE_EQ(p.heel_mass_kg, 0.5);
  EXPECT_DOUBLE_EQ(p.spring_stiffness_n_per_m, 26000.0);
  EXPECT_DOUBLE_EQ(p.gravity_mps2, 9.81);
  EXPECT_GE(p.internal_rate_hz, 100e3);
  EXPECT_FALSE(p.layers.motor || p.layers.screw || p.layers.friction || p.layers.end_stops);
  EXPECT_EQ(p.input_mode, SeaInputMode::Force);
}

TEST(SeaPlant, FreeFallBothMassesAccelerateDownAtG) {
  SeaPlant plant(thesis());  // spring neutral, F = 0, d = 0
  plant.step({}, 1e-3);
  EXPECT_NEAR(plant.truth().a1_mps2, -9.81, 1e-6);
  EXPECT_NEAR(plant.truth().a2_mps2, -9.81, 1e-6);
  EXPECT_NEAR(plant.state().x1_m, -0.5 * 9.81 * 1e-6, 1e-12);
  EXPECT_NEAR(plant.state().x2_m, -0.5 * 9.81 * 1e-6, 1e-12);
}

TEST(SeaPlant, ForceAndDisturbanceActOnTheRightMassUpwards) {
  // eq. 4.1: F on m1; eq. 4.2: d on m2; both positive upwards.
  auto p = thesis();
  p.gravity_mps2 = 0.0;
  SeaPlant a(p), b(p);
  a.step({10.0, 0.0, 0.0}, 1e-5);
  EXPECT_NEAR(a.truth().a1_mps2, 20.0, 0.05);
  EXPECT_NEAR(a.truth().a2_mps2, 0.0, 0.05);
  b.step({0.0, 0.0, 10.0}, 1e-5);
  EXPECT_NEAR(b.truth().a1_mps2, 0.0, 0.05);
  EXPECT_NEAR(b.truth().a2_mps2, 20.0, 0.05);
  EXPECT_LT(b.truth().spring_deflection_m, 1e-3);
  EXPECT_GT(b.truth().spring_deflection_m, 0.0);  // heel pushed up: spring compressed
}

TEST(SeaPlant, StaticDeflectionUnderGravityIsM2gOverK) {
  const auto p = thesis();
  SeaPlant plant(p);
  plant.reset(plant.hanging_rest_state(0.01));
  const SeaInput hold{weight_n(p), 0.0, 0.0};  // F = (m1 + m2) g holds the pair
  for (int k = 0; k < 1000; ++k) plant.step(hold, 1e-3);
  const double expected = -p.heel_mass_kg * p.gravity_mps2 / p.spring_stiffness_n_per_m;
  EXPECT_NEAR(expected, -1.8865e-4, 1e-8);  // 0.5*9.81/26000: heel hangs, spring stretched
  EXPECT_NEAR(plant.truth().spring_deflection_m, expected, 1e-12);
  EXPECT_NEAR(plant.truth().spring_force_n, p.heel_mass_kg * p.gravity_mps2, 1e-8);
  EXPECT_NEAR(plant.state().x1_m, 0.01, 1e-12);
  EXPECT_NEAR(plant.truth().x2_m, 0.01 + expected, 1e-12);
}

TEST(SeaPlant, DampedSystemSettlesToStaticDeflection) {
  auto p = thesis();
  p.layers.friction = true;
  p.friction.transmission_coulomb_n = 0.0;
  p.friction.heel_coulomb_n = 0.0;
  p.friction.heel_viscous_n_per_mps = 20.0;
  SeaPlant plant(p);  // released from the spring-neutral state
  for (int k = 0; k < 3000; ++k) plant.step({weight_n(p), 0.0, 0.0}, 1e-3);
  EXPECT_NEAR(plant.truth().spring_deflection_m, -p.heel_mass_kg * p.gravity_mps2 / 26000.0, 1e-9);
  EXPECT_NEAR(plant.truth().v2_mps, 0.0, 1e-9);
}

TEST(SeaPlant, FreeOscillationFrequencyMatchesTwoMassFormula) {
  const auto p = thesis();
  const double m1 = p.transmission_mass_kg, m2 = p.heel_mass_kg, k = p.spring_stiffness_n_per_m;
  const double f_expected = std::sqrt(k * (m1 + m2) / (m1 * m2)) / (2.0 * kPi);  // 51.33 Hz
  EXPECT_NEAR(f_expected, 51.326, 1e-3);
  SeaPlant plant(p);
  SeaState s = plant.hanging_rest_state(0.0);
  const double d_static = s.x2_m - s.x1_m;
  s.x1_m += 1e-3;  // stretch the spring by 1 mm more and let go
  plant.reset(s);
  const SeaInput hold{weight_n(p), 0.0, 0.0};
  const double dt = 1e-5;
  std::vector<double> crossings;
  double prev = plant.truth().spring_deflection_m - d_static;
  for (int i = 1; i <= 100000; ++i) {  // 1 s, ~51 periods
    plant.step(hold, dt);
    const double cur = plant.truth().spring_deflection_m - d_static;
    if ((prev < 0.0) != (cur < 0.0)) {
      crossings.push_back((i - 1) * dt + dt * prev / (prev - cur));  // linear interpolation
    }
    prev = cur;
  }
  ASSERT_GT(crossings.size(), 100u);
  const double half_periods = static_cast<double>(crossings.size() - 1);
  const double f_measured = half_periods / (2.0 * (crossings.back() - crossings.front()));
  EXPECT_NEAR(f_measured, f_expected, 1e-4 * f_expected);
}

TEST(SeaPlant, EnergyConservedWithoutFrictionRk4DriftBounded) {
  const auto p = thesis();
  SeaPlant plant(p);
  SeaState s;
  s.x1_m = 0.002;
  s.x2_m = -0.001;
  s.v1_mps = 0.1;
  plant.reset(s);
  const auto& t0 = plant.truth();
  const double e0 = t0.kinetic_energy_j + t0.spring_energy_j + t0.gravity_energy_j;
  ASSERT_GT(t0.spring_energy_j, 0.1);
  double max_drift = 0.0;
  const SeaInput hold{weight_n(p), 0.0, 0.0};  // CoM at rest on average: bounded motion
  for (int k = 0; k < 10000; ++k) {            // 10 s at a 1 kHz tick = 1e6 RK4 steps
    plant.step(hold, 1e-3);
    const auto& t = plant.truth();
    const double e = t.kinetic_energy_j + t.spring_energy_j + t.gravity_energy_j - t.work_input_j;
    max_drift = std::max(max_drift, std::abs(e - e0));
    EXPECT_EQ(t.energy_dissipated_j, 0.0);
  }
  // RK4 at w*h = 322.5 rad/s * 1e-5 s = 3.2e-3: local energy error ~ (w h)^6, here < 1e-9 J
  // per J over 1e6 steps; allow 1e-8 relative.
  EXPECT_LT(max_drift, 1e-8 * e0);
  EXPECT_LT(std::abs(plant.truth().energy_balance_error_j), 1e-8 * e0);
}

TEST(SeaPlant, ZeroOrderHoldSubstepsEqualManualSubsteps) {
  // One 1 ms tick at 100 kHz == 100 ticks of 10 us with the same held input.
  const auto p = thesis();
  SeaPlant a(p), b(p);
  const SeaInput in{12.0, 0.0, -3.0};
  a.step(in, 1e-3);
  for (int k = 0; k < 100; ++k) b.step(in, 1e-5);
  EXPECT_NEAR(a.state().x1_m, b.state().x1_m, 1e-15);
  EXPECT_NEAR(a.state().x2_m, b.state().x2_m, 1e-15);
  EXPECT_NEAR(a.state().time_s, 1e-3, 1e-15);
}

TEST(SeaPlant, HeelEndStopHoldsAgainstLoadAndBouncesWithLoss) {
  auto p = thesis();
  p.layers.end_stops = true;
  p.layers.friction = true;  // viscous only, so the nut's spring oscillation dies out
  p.friction.transmission_coulomb_n = p.friction.heel_coulomb_n = 0.0;
  p.friction.transmission_viscous_n_per_mps = 20.0;
  SeaPlant plant(p);
  // Push the heel down hard: d = -100 N, nut held by F = m1 g (balance of m1 only).
  const SeaInput push{p.transmission_mass_kg * p.gravity_mps2, 0.0, -100.0};
  double min_x2 = 1.0;
  for (int k = 0; k < 2000; ++k) {
    plant.step(push, 1e-3);
    min_x2 = std::min(min_x2, plant.truth().x2_m);
  }
  const auto& t = plant.truth();
  // Rest: stop force balances the load: F_stop = 100 + m2 g - spring force, penetration tiny.
  EXPECT_NEAR(t.heel_stop_force_n + t.spring_force_n, 100.0 + p.heel_mass_kg * 9.81, 0.5);
  EXPECT_NEAR(t.x2_m, p.end_stops.heel_min_m - t.heel_stop_force_n / p.end_stops.stiffness_n_per_m, 1e-6);
  // Impact after a 20 mm run under 100 N: ~1 kN peak contact force, < 2 mm penetration.
  EXPECT_GT(min_x2, p.end_stops.heel_min_m - 2e-3);
  EXPECT_GT(t.energy_dissipated_j, 0.0);  // contact damping dissipated
  // The contact force has a kink at pen = 0, so RK4 is locally low order at each impact.
  EXPECT_LT(std::abs(t.energy_balance_error_j), 1e-5 * std::abs(t.work_disturbance_j));

  // Bounce: a free heel (spring removed) hits the upper stop at 0.5 m/s and comes back
  // slower. Coefficient of restitution of the clipped spring-damper contact.
  auto q = thesis();
  q.layers.end_stops = true;
  q.gravity_mps2 = 0.0;
  q.spring_stiffness_n_per_m = 0.0;
  SeaPlant bounce(q);
  SeaState s;
  s.x2_m = q.end_stops.heel_max_m - 1e-3;
  s.v2_mps = 0.5;
  bounce.reset(s);
  double max_x2 = -1.0;
  for (int k = 0; k < 200; ++k) {
    bounce.step({}, 1e-4);  // 20 ms
    max_x2 = std::max(max_x2, bounce.truth().x2_m);
  }
  const double e = -bounce.truth().v2_mps / 0.5;
  EXPECT_GT(e, 0.3);
  EXPECT_LT(e, 0.9);
  EXPECT_LT(max_x2 - q.end_stops.heel_max_m, 0.5 * std::sqrt(0.5 / 1e6) + 1e-4);  // < v*sqrt(m/k)
  EXPECT_LT(std::abs(bounce.truth().energy_balance_error_j), 1e-5 * 0.5 * 0.5 * 0.5 * 0.5);
  std::printf("restitution %.3f, max penetration %.3g m\n", e, max_x2 - q.end_stops.heel_max_m);
}

TEST(SeaPlant, DeterministicAndResettable) {
  auto p = sea_realistic_preset().plant;
  SeaPlant a(p), b(p);
  for (int k = 0; k < 500; ++k) {
    const SeaInput in{0.0, 3.0 * std::sin(0.01 * k), -20.0 * std::cos(0.02 * k)};
    a.step(in, 1e-3);
    b.step(in, 1e-3);
  }
  EXPECT_EQ(a.state().x1_m, b.state().x1_m);
  EXPECT_EQ(a.state().x2_m, b.state().x2_m);
  EXPECT_EQ(a.state().current_a, b.state().current_a);
  a.reset(SeaState{});
  EXPECT_EQ(a.state().x1_m, 0.0);
  EXPECT_EQ(a.truth().energy_balance_error_j, 0.0);
}

namespace {
// Appendix C lines 214-219: eq. 4.1-4.2 integrated with semi-implicit Euler,
//   z_m'' = -g - a_1 (z_m - z_h) + a_2 F,  z_h'' = a_3 (z_m - z_h) - g + a_4 d
// (a_1 = k/m1, a_2 = 1/m1, a_3 = k/m2, a_4 = 1/m2), here with `sub` Euler substeps per 10 us
// input sample. Returns the largest deviation from the SeaPlant trajectory.
double appendix_c_deviation(int sub) {
  const double m1 = 0.5, m2 = 0.5, k = 26e3, g = 9.81, dt = 1e-5, h = dt / sub;
  const double a_1 = k / m1, a_2 = 1 / m1, a_3 = k / m2, a_4 = 1 / m2;
  double z_m = 0, z_m_dot = 0, z_h = 0, z_h_dot = 0, max_diff = 0.0;
  SeaPlant plant(sea_thesis_preset().plant);
  for (int i = 0; i < 20000; ++i) {  // 0.2 s
    const double t = i * dt;
    const double F = 12.0 + 3.0 * std::sin(2 * kPi * 2 * t);
    const double d = 10.0 - 40.0 * std::sin(2 * kPi * 3 * t);  // swing d = 10 N (line 113)
    for (int j = 0; j < sub; ++j) {
      const double z_m_ddot = -g - a_1 * (z_m - z_h) + a_2 * F;
      z_m_dot += z_m_ddot * h;
      z_m += z_m_dot * h;
      const double z_h_ddot = a_3 * z_m - a_3 * z_h - g + a_4 * d;
      z_h_dot += z_h_ddot * h;
      z_h += z_h_dot * h;
    }
    plant.step({F, 0.0, d}, dt);
    max_diff = std::max({max_diff, std::abs(plant.state().x1_m - z_m), std::abs(plant.state().x2_m - z_h)});
  }
  EXPECT_LT(plant.state().x1_m, -0.1);  // it really moved
  return max_diff;
}
}  // namespace

TEST(SeaPlant, MatchesThesisAppendixCPlantIntegration) {
  // The thesis' first-order Euler converges to SeaPlant's RK4 trajectory: the deviation
  // shrinks 10x per 10x smaller Euler step (at the thesis dt = 1e-5 s it is 3.5 mm after
  // 0.2 s of this 80 m/s^2 forcing; that is Euler's error, not the model's).
  const double e1 = appendix_c_deviation(1), e10 = appendix_c_deviation(10), e100 = appendix_c_deviation(100);
  EXPECT_LT(e100, 1e-4);
  EXPECT_NEAR(e1 / e10, 10.0, 2.0);
  EXPECT_NEAR(e10 / e100, 10.0, 2.0);
}

TEST(SeaPlant, RejectsUnusableParameters) {
  auto p = thesis();
  p.internal_rate_hz = 1e3;
  EXPECT_THROW(SeaPlant{p}, std::invalid_argument);
  p = thesis();
  p.screw.efficiency = 1.2;
  EXPECT_THROW(SeaPlant{p}, std::invalid_argument);
  p = thesis();  // 10 kHz with sharp Coulomb friction on the bare 0.5 kg nut: unstable
  p.layers.friction = true;
  p.internal_rate_hz = 10e3;
  EXPECT_NE(std::string(validate(p)), "");
  p.internal_rate_hz = 100e3;
  EXPECT_STREQ(validate(p), "");
  EXPECT_STREQ(validate(sea_realistic_preset().plant), "");
  EXPECT_STREQ(validate(thesis()), "");
}
