// talus_cable_plant: the cable-driven ankle orthosis simulator (IFAC 2024 eq. 1-3, Sec. 5).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "alloc_counter.hpp"
#include "talus/cable_plant/ankle_model.hpp"
#include "talus/cable_plant/cable_plant.hpp"
#include "talus/cable_plant/healthy_gait.hpp"

using namespace talus::cable_plant;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Human off, no noise: the mechanics alone.
CablePlantParams bare_params() {
  CablePlantParams p;
  p.human.enabled = false;
  p.sensor_noise = false;
  return p;
}

// Every dissipative or non-conservative element switched off.
CablePlantParams lossless_params() {
  CablePlantParams p = bare_params();
  p.ankle.damping_b1_nm = 0.0;
  p.ankle.damping_b3_nms_per_rad = 0.0;
  p.cable.damping_ns_per_m = 0.0;
  p.cable.sheath_friction_coeff = 0.0;
  p.motor.viscous_damping_nms_per_rad = 0.0;
  p.motor.coulomb_friction_nm = 0.0;
  p.motor.gear_efficiency = 1.0;
  p.drive.current_time_constant_s = 0.0;  // ideal drive, command 0 A
  return p;
}

// Motor angle that gives cable stretch s at ankle angle q.
double motor_angle_for(const CablePlant& plant, double q, double stretch_m) {
  const auto& c = plant.params().cable;
  return plant.taut_motor_angle_rad(q) + plant.params().motor.gear_ratio * stretch_m / c.spool_radius_m;
}

}  // namespace

TEST(CableModel, SlackCableHasNoTensionWhateverItsRate) {
  const CableParams c;
  for (double s : {-0.01, -1e-6, 0.0}) {
    for (double sd : {-1.0, 0.0, 1.0, 50.0}) EXPECT_EQ(CablePlant::cable_tension_n(c, s, sd), 0.0) << s << " " << sd;
  }
}

TEST(CableModel, TautTensionIsStiffnessTimesStretchPlusDamping) {
  CableParams c;
  c.damping_ns_per_m = 0.0;
  for (double s : {1e-5, 1e-4, 2e-3}) EXPECT_DOUBLE_EQ(CablePlant::cable_tension_n(c, s, 0.3), c.stiffness_n_per_m * s);
  c.damping_ns_per_m = 20.0;
  EXPECT_DOUBLE_EQ(CablePlant::cable_tension_n(c, 1e-3, 0.1), c.stiffness_n_per_m * 1e-3 + 20.0 * 0.1);
  // A damper unloading faster than the spring can follow must not make the cable push.
  EXPECT_EQ(CablePlant::cable_tension_n(c, 1e-4, -10.0), 0.0);
}

TEST(CablePlant, TensionEqualsStiffnessTimesStretchInTheStateAndLoadCell) {
  CablePlant plant(bare_params());
  const double s0 = 1.5e-3;
  CablePlantState st;
  st.ankle_angle_rad = 0.05;
  st.motor_angle_rad = motor_angle_for(plant, st.ankle_angle_rad, s0);
  plant.set_state(st);
  const auto& t = plant.truth();
  EXPECT_NEAR(t.cable_stretch_m, s0, 1e-12);
  EXPECT_FALSE(t.cable_slack);
  EXPECT_NEAR(t.cable_tension_n, plant.params().cable.stiffness_n_per_m * s0, 1e-9);
  EXPECT_NEAR(t.cable_torque_nm, plant.params().cable.ankle_lever_m * t.cable_tension_n, 1e-12);
  // Load cell: 16-bit +-10 V at 22.5 mV/N -> 0.014 N per code, no noise here.
  EXPECT_NEAR(plant.measurement().cable_tension_n, t.cable_tension_n, 0.02);
}

TEST(CablePlant, SlackCableTransmitsNoForce) {
  // Two plants, motor parked 150 mm and 300 mm behind "just taut": while slack, the motor position
  // must not matter at all, the tension stays exactly zero and the ankle swings freely.
  CablePlant near(bare_params()), far(bare_params());
  for (CablePlant* p : {&near, &far}) {
    CablePlantState st;
    st.ankle_angle_rad = 0.1;
    st.ankle_velocity_radps = 1.0;
    st.motor_angle_rad = motor_angle_for(*p, 0.1, p == &near ? -0.15 : -0.30);
    p->set_state(st);
  }
  const HealthyAnkleSample none{};
  for (int k = 0; k < 1500; ++k) {
    near.step({0.0}, none);
    far.step({0.0}, none);
    ASSERT_TRUE(near.truth().cable_slack) << k;
    ASSERT_EQ(near.truth().cable_tension_n, 0.0);
    ASSERT_EQ(near.truth().cable_torque_nm, 0.0);
    ASSERT_DOUBLE_EQ(near.truth().ankle_angle_rad, far.truth().ankle_angle_rad) << k;
  }
}

TEST(CablePlant, StaticEquilibriumUnderGravityAndPassiveMoment) {
  CablePlant plant(bare_params());
  CablePlantState st;
  st.motor_angle_rad = motor_angle_for(plant, 0.0, -0.08);  // cable far slack
  plant.set_state(st);
  for (int k = 0; k < 25000; ++k) plant.step({0.0}, HealthyAnkleSample{});  // overdamped: tau ~ 2 s
  const auto& a = plant.params().ankle;
  const double q_eq = static_equilibrium_rad(a);
  ASSERT_TRUE(std::isfinite(q_eq));
  EXPECT_NEAR(plant.truth().ankle_angle_rad, q_eq, 1e-4);
  EXPECT_NEAR(plant.truth().ankle_velocity_radps, 0.0, 1e-3);
  EXPECT_NEAR(passive_elastic_nm(a, q_eq) + gravity_moment_nm(a, q_eq), 0.0, 1e-9);
  // Relaxed foot rests plantarflexed (K3 = 13.3 deg without gravity; gravity adds to it).
  EXPECT_LT(q_eq, -13.0 * kDeg);
  EXPECT_GT(q_eq, -30.0 * kDeg);
  std::printf("[ measured ] static equilibrium %.2f deg\n", q_eq / kDeg);
}

TEST(CablePlant, PassiveModelMatchesPaperFormInPlantarflexionCoordinates) {
  // f_paper(p) = K1 exp(-K2 p)(p - K3) with p = -q; Talus uses f(q) = -f_paper(-q).
  const AnkleParams a;
  for (double q : {-0.4, -0.1, 0.0, 0.2}) {
    const double p = -q;
    const double paper = a.passive_k1_nm_per_rad * std::exp(-a.passive_k2_per_rad * p) * (p - a.passive_k3_rad);
    EXPECT_NEAR(passive_elastic_nm(a, q), -paper, 1e-12);
  }
  // Potentials are consistent with the moments (central differences).
  for (double q : {-0.3, 0.0, 0.25}) {
    const double h = 1e-6;
    EXPECT_NEAR((passive_potential_j(a, q + h) - passive_potential_j(a, q - h)) / (2 * h), passive_elastic_nm(a, q),
                1e-6);
    EXPECT_NEAR((gravity_potential_j(a, q + h) - gravity_potential_j(a, q - h)) / (2 * h), gravity_moment_nm(a, q),
                1e-6);
  }
}

TEST(CablePlant, EnergyIsConservedWithDampingOff) {
  CablePlant plant(lossless_params());
  CablePlantState st;
  st.ankle_angle_rad = 0.0;
  st.ankle_velocity_radps = 2.0;
  st.motor_angle_rad = motor_angle_for(plant, 0.0, 2e-3);  // 40 N to start with
  plant.set_state(st);
  const double e0 = plant.truth().stored_energy_j;
  double worst = 0.0;
  int slack_ticks = 0, taut_ticks = 0;
  for (int k = 0; k < 3000; ++k) {
    plant.step({0.0}, HealthyAnkleSample{});
    worst = std::max(worst, std::abs(plant.truth().stored_energy_j - e0));
    (plant.truth().cable_slack ? slack_ticks : taut_ticks)++;
  }
  // The run crosses slack <-> taut many times (the kink of the unilateral spring is the only
  // source of RK4 error beyond O(dt^4)).
  EXPECT_GT(slack_ticks, 100);
  EXPECT_GT(taut_ticks, 100);
  EXPECT_LT(worst / std::abs(e0), 1e-6) << "E0 = " << e0 << " J";
  EXPECT_NEAR(plant.truth().dissipated_j, 0.0, 1e-12);
  std::printf("[ measured ] lossless: max |E - E0| = %.3g J of %.3g J\n", worst, e0);
}

TEST(CablePlant, EnergyBookkeepingBalancesWithAllLosses) {
  // Full model (human, friction, sheath, gear losses, current drive): stored - stored0 = in - dissipated.
  CablePlantParams p;
  p.sensor_noise = false;
  p.disturbance.sine_amplitude_nm = 1.0;
  p.disturbance.noise_rms_nm = 0.5;
  HealthyGaitParams g;
  CableRig rig(p, g, 3);
  for (int k = 0; k < 4000; ++k) {
    const double i = 1.0 + 2.0 * std::sin(0.01 * k) + ((k / 37) % 2 ? 1.5 : -1.0);
    rig.step({i});
  }
  const auto& t = rig.plant().truth();
  const double lhs = t.stored_energy_j - t.stored_energy_start_j;
  const double rhs = t.work_in_j - t.dissipated_j;
  EXPECT_GT(t.dissipated_j, 0.5);
  EXPECT_NEAR(lhs, rhs, 1e-6 * (std::abs(t.work_in_j) + t.dissipated_j));
  std::printf("[ measured ] bookkeeping: dE = %.6f J, W_in - W_diss = %.6f J (W_diss = %.3f J)\n", lhs, rhs,
              t.dissipated_j);
}

TEST(CablePlant, VirtualHumanFollowsHealthyGaitUnlessPushed) {
  CablePlantParams p;
  p.sensor_noise = false;
  HealthyGaitParams g;
  // Cable parked slack: the ankle must follow the healthy trajectory.
  {
    CableRig rig(p, g, 1);
    CablePlantState st = rig.plant().state();
    st.motor_angle_rad -= 120.0;  // ~0.2 m of slack
    rig.plant().set_state(st);
    double worst = 0.0;
    for (int k = 0; k < 3000; ++k) {
      rig.step({0.0});
      worst = std::max(worst, std::abs(rig.plant().truth().ankle_angle_rad - rig.plant().truth().healthy_angle_rad));
    }
    EXPECT_LT(worst, 2e-3);
  }
  // A steady pull perturbs it toward dorsiflexion.
  {
    CableRig rig(p, g, 1);
    double mean_dev = 0.0;
    int n = 0;
    for (int k = 0; k < 3000; ++k) {
      rig.step({3.0});
      if (k > 1000) {
        mean_dev += rig.plant().truth().ankle_angle_rad - rig.plant().truth().healthy_angle_rad;
        ++n;
      }
    }
    EXPECT_GT(mean_dev / n, 1.0 * kDeg);
  }
}

TEST(CablePlant, SensorsQuantiseAndTrackTheTruth) {
  CablePlantParams p;
  HealthyGaitParams g;
  CableRig rig(p, g, 5);
  talus::sim::QuadratureEncoder ankle(p.sensors.ankle_encoder), motor(p.sensors.motor_encoder);
  for (int k = 0; k < 1200; ++k) {
    rig.step({1.0});
    const auto& m = rig.plant().measurement();
    const auto& t = rig.plant().truth();
    ASSERT_LE(std::abs(m.ankle_angle_rad - t.ankle_angle_rad), 0.5 * ankle.resolution_rad() + 1e-12);
    ASSERT_LE(std::abs(m.motor_angle_rad - t.motor_angle_rad), 0.5 * motor.resolution_rad() + 1e-12);
    ASSERT_NEAR(m.cable_tension_n, t.cable_tension_n, 1.5);  // 0.2 N rms noise
    ASSERT_NEAR(m.motor_current_a, t.motor_current_a, 0.05);
    ASSERT_EQ(m.hw_time_ns, static_cast<std::int64_t>(k + 1) * 1000000);
    if (t.gait_phase > 0.7) {
      EXPECT_LT(m.heel_fsr_v, 0.1);  // swing: unloaded
    }
    if (t.gait_phase > 0.05 && t.gait_phase < 0.2) {
      EXPECT_GT(m.heel_fsr_v, 3.0);  // loading response: heel fully loaded
    }
  }
  // FSR channel voltage rises with load.
  const talus::sim::Fsr402 fsr(p.sensors.fsr);
  EXPECT_LT(fsr.divider_voltage(0.1 * p.sensors.heel_full_load_force_n),
            fsr.divider_voltage(0.5 * p.sensors.heel_full_load_force_n));
}

TEST(CablePlant, DeterministicPerSeed) {
  CablePlantParams p;
  p.disturbance.noise_rms_nm = 0.3;
  HealthyGaitParams g;
  CableRig a(p, g, 42), b(p, g, 42), c(p, g, 43);
  bool differs = false;
  for (int k = 0; k < 2000; ++k) {
    const double i = 1.0 + std::sin(0.003 * k);
    const auto& ma = a.step({i});
    const auto& mb = b.step({i});
    const auto& mc = c.step({i});
    ASSERT_EQ(ma.load_cell_adc, mb.load_cell_adc);
    ASSERT_EQ(ma.ankle_encoder_counts, mb.ankle_encoder_counts);
    ASSERT_EQ(a.plant().truth().ankle_angle_rad, b.plant().truth().ankle_angle_rad);
    differs = differs || ma.load_cell_adc != mc.load_cell_adc;
  }
  EXPECT_TRUE(differs);
  a.reset(42);
  b.reset(42);
  for (int k = 0; k < 100; ++k) ASSERT_EQ(a.step({0.5}).load_cell_adc, b.step({0.5}).load_cell_adc);
}

TEST(CablePlant, InternalRateAndValidation) {
  CablePlantParams p;
  EXPECT_EQ(CablePlant(p).substeps_per_tick(), 10);
  p.internal_rate_hz = 25000.0;
  EXPECT_EQ(CablePlant(p).substeps_per_tick(), 25);
  p.internal_rate_hz = 5000.0;
  EXPECT_THROW(CablePlant{p}, std::invalid_argument);
  CablePlantParams q;
  q.cable.stiffness_n_per_m = -1.0;
  EXPECT_THROW(CablePlant{q}, std::invalid_argument);
}

TEST(CablePlant, StepDoesNotAllocate) {
  CablePlantParams p;
  p.disturbance.noise_rms_nm = 0.2;
  HealthyGaitParams g;
  CableRig rig(p, g, 9);
  rig.step({0.5});
  talus::test::alloc_count_begin();
  for (int k = 0; k < 3000; ++k) rig.step({0.5 + 0.001 * k});
  EXPECT_EQ(talus::test::alloc_count_end(), 0u);
}
