// Transmission layers: RE 40 motor behind the drive's PI current loop with bus-voltage
// saturation and back-EMF, ball screw (thesis eq. 3.1), energy accounting with all layers.
#include <gtest/gtest.h>

#include <cmath>

#include "talus/sim/sea_plant.hpp"

using namespace talus::sim;

namespace {
constexpr double kPi = 3.14159265358979323846;

// A plant whose nut barely accelerates (1e6 kg, no gravity): it moves at the imposed speed
// for the few milliseconds the electrical transients take.
SeaPlantParams speed_clamped(bool motor, bool screw) {
  SeaPlantParams p = sea_thesis_preset().plant;
  p.transmission_mass_kg = 1.0e6;
  p.gravity_mps2 = 0.0;
  p.input_mode = SeaInputMode::Current;
  p.layers.motor = motor;
  p.layers.screw = screw;
  return p;
}

SeaState moving_at(double v1_mps) {
  SeaState s;
  s.v1_mps = s.v2_mps = v1_mps;
  return s;
}

double screw_n(const SeaPlantParams& p) { return 2.0 * kPi / p.screw.lead_m; }
}  // namespace

TEST(SeaDrive, Eq31ThesisSizingNumber) {
  // Thesis §3.1: 1100 N axial load, 2 mm lead, 90 % -> 0.39 Nm.
  const ScrewParams s;
  EXPECT_NEAR(1100.0 * s.lead_m / (2.0 * kPi * s.efficiency), 0.389, 0.001);
  const MotorParams m;
  // Datasheet self-consistency: stall torque 2.28 Nm, mechanical time constant 4.67 ms.
  EXPECT_NEAR(m.torque_constant_nm_per_a * 24.0 / m.terminal_resistance_ohm, 2.28, 0.02);
  EXPECT_NEAR(
      m.terminal_resistance_ohm * m.rotor_inertia_kgm2 / (m.torque_constant_nm_per_a * m.torque_constant_nm_per_a),
      4.67e-3, 0.02e-3);
}

TEST(SeaDrive, CurrentLoopIsFirstOrderAtItsBandwidth) {
  auto p = speed_clamped(true, false);
  SeaPlant plant(p);
  const double tau = 1.0 / (2.0 * kPi * p.drive.current_loop_bandwidth_hz);
  const SeaInput in{0.0, 2.0, 0.0};
  plant.step(in, tau);
  EXPECT_NEAR(plant.truth().motor_current_a, 2.0 * (1.0 - std::exp(-1.0)), 0.02);
  plant.step(in, 10.0 * tau);
  EXPECT_NEAR(plant.truth().motor_current_a, 2.0, 1e-3);
  EXPECT_NEAR(plant.truth().motor_torque_nm, 2.0 * 0.0302, 1e-4);
}

TEST(SeaDrive, DriveCurrentLimitClampsCommand) {
  auto p = speed_clamped(true, false);
  SeaPlant plant(p);
  plant.step({0.0, 40.0, 0.0}, 5e-3);
  EXPECT_NEAR(plant.truth().current_ref_a, p.drive.current_limit_a, 1e-12);
  EXPECT_NEAR(plant.truth().motor_current_a, p.drive.current_limit_a, 1e-3);
}

TEST(SeaDrive, BackEmfCapsCurrentAtSpeed) {
  // Steady state with V saturated at +V_bus: i = (V_bus - Ke*w)/R. Current achievable
  // falls with speed; when braking (w < 0) the back-EMF helps instead.
  auto p = speed_clamped(true, false);
  p.drive.current_limit_a = 100.0;
  const double n = screw_n(p), kt = p.motor.torque_constant_nm_per_a;
  const double r = p.motor.terminal_resistance_ohm, vbus = p.drive.bus_voltage_v;
  const double i_cmd = 60.0;
  double prev = 1e9;
  for (double w : {0.0, 200.0, 400.0, 600.0, 700.0}) {
    SeaPlant plant(p, moving_at(w / n));
    plant.step({0.0, i_cmd, 0.0}, 5e-3);
    const double expect = std::min(i_cmd, (vbus - kt * w) / r);
    EXPECT_NEAR(plant.truth().motor_current_a, expect, 0.01 * expect + 0.01) << "w=" << w;
    EXPECT_NEAR(plant.truth().motor_speed_radps, w, 0.5);  // rotor inertia still there
    EXPECT_LT(plant.truth().motor_current_a, prev + 1e-9);
    if (w >= 200.0) {
      EXPECT_TRUE(plant.truth().voltage_saturated);
    }
    prev = plant.truth().motor_current_a;
  }
  SeaPlant braking(p, moving_at(-400.0 / n));
  braking.step({0.0, i_cmd, 0.0}, 5e-3);
  EXPECT_NEAR(braking.truth().motor_current_a, i_cmd, 0.05);
}

TEST(SeaDrive, NoLoadNutSpeedLimitedByBusVoltage) {
  // Full current up, no spring load on the far side: the nut cannot exceed V_bus/(Ke*n).
  auto p = sea_realistic_preset().plant;
  p.layers.end_stops = false;
  SeaPlant plant(p);
  double v_max = 0.0;
  for (int k = 0; k < 1500; ++k) {
    plant.step({0.0, 5.0, 0.0}, 1e-3);
    v_max = std::max(v_max, plant.truth().v1_mps);
  }
  const double v_limit = p.drive.bus_voltage_v / (p.motor.torque_constant_nm_per_a * screw_n(p));
  EXPECT_NEAR(v_limit, 0.253, 0.001);  // 24 V / 0.0302 V*s/rad = 795 rad/s = 7590 rpm
  EXPECT_LT(v_max, v_limit);
  EXPECT_GT(v_max, 0.8 * v_limit);
}

TEST(SeaDrive, BallScrewForceFromCurrentMatchesEq31) {
  // Ideal current source (motor layer off) through the lossy screw, nut moving at 0.1 m/s.
  const double i = 5.0;
  auto p = speed_clamped(false, true);
  const double kt = p.motor.torque_constant_nm_per_a, lead = p.screw.lead_m;
  const double t = kt * i;
  {
    SeaPlant up(p, moving_at(0.1));  // driving: F = 2*pi*eta*T/p (eq. 3.1)
    up.step({0.0, i, 0.0}, 1e-4);
    EXPECT_NEAR(up.truth().actuator_force_n, 2.0 * kPi * p.screw.efficiency * t / lead, 0.05);
    EXPECT_NEAR(up.truth().actuator_force_n, 426.9, 0.1);
  }
  {
    SeaPlant down(p, moving_at(-0.1));  // back-driven: F = 2*pi*T/(p*eta')
    down.step({0.0, i, 0.0}, 1e-4);
    EXPECT_NEAR(down.truth().actuator_force_n, 2.0 * kPi * t / (lead * p.screw.backdrive_efficiency), 0.05);
  }
  {
    auto q = speed_clamped(true, true);  // through the real motor + current loop
    SeaPlant up(q, moving_at(0.1));
    up.step({0.0, i, 0.0}, 5e-3);
    EXPECT_NEAR(up.truth().actuator_force_n, 2.0 * kPi * q.screw.efficiency * t / lead, 0.5);
  }
  {
    auto q = speed_clamped(true, true);  // force command -> i_ref via eq. 3.1 inverted
    q.input_mode = SeaInputMode::Force;
    SeaPlant up(q, moving_at(0.05));
    up.step({200.0, 0.0, 0.0}, 5e-3);
    EXPECT_NEAR(up.truth().current_ref_a, 200.0 * lead / (2.0 * kPi * 0.9 * kt), 1e-9);
    EXPECT_NEAR(up.truth().actuator_force_n, 200.0, 0.3);
  }
}

TEST(SeaDrive, ReflectedInertiaOfRealisticTransmission) {
  const auto p = sea_realistic_preset().plant;
  SeaPlant plant(p);
  const double j = p.motor.rotor_inertia_kgm2 + p.screw.screw_inertia_kgm2 + p.screw.coupling_inertia_kgm2;
  EXPECT_NEAR(plant.reflected_mass_kg(), j * screw_n(p) * screw_n(p), 1e-9);
  EXPECT_NEAR(plant.reflected_mass_kg(), 186.2, 0.5);  // the 2 mm lead makes the rotor dominate
  SeaPlant thesis_plant(sea_thesis_preset().plant);
  EXPECT_EQ(thesis_plant.reflected_mass_kg(), 0.0);
}

TEST(SeaDrive, EnergyBalanceClosesWithAllLayers) {
  // Bus work + disturbance work = stored + dissipated, every loss term positive.
  auto p = sea_realistic_preset().plant;
  SeaPlant plant(p);
  double prev_diss = 0.0, scale = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double t = 1e-3 * k;
    const SeaInput in{0.0, 4.5 * std::sin(2.0 * kPi * 1.5 * t), -150.0 * std::max(0.0, std::sin(2.0 * kPi * t))};
    plant.step(in, 1e-3);
    const auto& tr = plant.truth();
    EXPECT_GE(tr.energy_dissipated_j, prev_diss - 1e-12) << "k=" << k;
    prev_diss = tr.energy_dissipated_j;
    scale = std::max(scale, std::abs(tr.work_input_j) + std::abs(tr.work_disturbance_j));
  }
  ASSERT_GT(scale, 1.0);
  EXPECT_LT(std::abs(plant.truth().energy_balance_error_j), 1e-6 * scale);
}

TEST(SeaDrive, ZeroCurrentHoldCreepsNoFasterThanSmoothingPredicts) {
  // Known limitation of the tanh Coulomb model: no true stiction. With i = 0 the weight
  // (m1 + m2) g = 9.81 N back-drives the screw against ~17.6 N of reflected Coulomb
  // friction (motor 4.14 mNm * n / eta' + nut 2 N + heel 1 N) and creeps at
  // v_s * atanh(9.81 / 17.6) = 0.13 mm/s instead of sticking.
  auto p = sea_realistic_preset().plant;
  SeaPlant plant(p, SeaPlant(p).hanging_rest_state(0.0));
  for (int k = 0; k < 3000; ++k) plant.step({}, 1e-3);
  const double n = 2.0 * kPi / p.screw.lead_m;
  const double fc = p.friction.motor_coulomb_nm * n / p.screw.backdrive_efficiency + p.friction.transmission_coulomb_n +
                    p.friction.heel_coulomb_n;
  const double v_pred = -p.friction.coulomb_smoothing_mps * std::atanh(9.81 / fc);
  EXPECT_NEAR(plant.truth().v1_mps, v_pred, 0.15 * std::abs(v_pred));
  EXPECT_LT(std::abs(plant.truth().v1_mps), 2e-4);
}
