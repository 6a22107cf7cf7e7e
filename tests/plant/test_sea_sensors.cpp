// The thesis sensor chain composed on the plant truth: reconstruction, units, signs, seeds.
#include <gtest/gtest.h>

#include <cmath>

#include "talus/sim/sea_plant.hpp"
#include "talus/sim/sea_sensors.hpp"

using namespace talus::sim;

namespace {
constexpr double kPi = 3.14159265358979323846;

SeaTruth truth_at(double x1, double x2, double v1 = 0.0, double v2 = 0.0, double i = 0.0) {
  SeaTruth t;
  t.x1_m = x1;
  t.x2_m = x2;
  t.v1_mps = v1;
  t.v2_mps = v2;
  t.spring_deflection_m = x2 - x1;
  t.motor_angle_rad = 2.0 * kPi * x1 / 0.002;
  t.motor_current_a = i;
  return t;
}
}  // namespace

TEST(SeaSensors, IdealThesisChainReturnsTruth) {
  const auto p = sea_thesis_preset();
  SeaSensors s(p.sensors, p.plant.screw.lead_m);
  const auto& f = s.sample(truth_at(0.0123, 0.0101, 0.2, -0.1, 1.5), 10.0, 1e-3);
  EXPECT_NEAR(f.transmission_position_m, 0.0123, 1e-15);
  EXPECT_NEAR(f.spring_deflection_m, 0.0101 - 0.0123, 1e-15);
  EXPECT_NEAR(f.heel_position_m, 0.0101, 1e-15);
  EXPECT_DOUBLE_EQ(f.transmission_velocity_mps, 0.2);
  EXPECT_DOUBLE_EQ(f.heel_velocity_mps, -0.1);
  EXPECT_NEAR(f.arch_load_estimate_n, 10.0, 1e-6);
}

TEST(SeaSensors, RawCountsAndResolutions) {
  auto p = sea_realistic_preset();
  p.sensors.noise = false;
  SeaSensors s(p.sensors, p.plant.screw.lead_m);
  // Nut at +1 mm: half a motor turn = 2048 quadrature counts; 0.49 um per count.
  const auto& f = s.sample(truth_at(0.001, 0.001), 0.0, 1e-3);
  EXPECT_EQ(f.encoder_count, 2048);
  EXPECT_NEAR(f.transmission_position_m, 0.001, 1e-12);
  // Zero deflection: wiper mid-travel, 2.5 V, code 2048.
  EXPECT_EQ(f.pot_code, 2048u);
  EXPECT_NEAR(f.spring_deflection_m, 0.0, 1e-12);
  // Pot LSB in deflection: 50 mm / 4096 = 12.2 um.
  const auto& g = s.sample(truth_at(0.0, 0.00122), 0.0, 1e-3);
  EXPECT_EQ(g.pot_code, 2048u + 100u);
  EXPECT_NEAR(g.spring_deflection_m, 100 * 0.05 / 4096.0, 1e-12);
  // Heel below the nut (hanging): deflection negative, heel = x1 + deflection.
  const auto& h = s.sample(truth_at(0.01, 0.01 - 1.8865e-4), 0.0, 1e-3);
  EXPECT_NEAR(h.spring_deflection_m, -1.8865e-4, 0.5 * 0.05 / 4096 + 1e-12);
  EXPECT_NEAR(h.heel_position_m, 0.01 - 1.8865e-4, 0.5 * 0.05 / 4096 + 1e-6);
}

TEST(SeaSensors, PotentiometerSaturatesAtTravelEnds) {
  auto p = sea_realistic_preset();
  p.sensors.noise = false;
  SeaSensors s(p.sensors, p.plant.screw.lead_m);
  EXPECT_EQ(s.sample(truth_at(0.0, 0.040), 0.0, 1e-3).pot_code, 4095u);
  EXPECT_EQ(s.sample(truth_at(0.0, -0.040), 0.0, 1e-3).pot_code, 0u);
  EXPECT_NEAR(s.frame().spring_deflection_m, -0.025, 1e-12);
}

TEST(SeaSensors, FsrChannelMonotoneAndDetectsHeelStrike) {
  auto p = sea_realistic_preset();
  SeaSensors s(p.sensors, p.plant.screw.lead_m);
  EXPECT_LT(s.sample(truth_at(0, 0), 0.0, 1e-3).fsr_voltage_v, 0.02);  // unloaded: ~5 mV
  std::uint32_t prev = 0;
  for (double load : {0.5, 2.0, 10.0, 50.0, 400.0}) {
    const auto code = s.sample(truth_at(0, 0), load, 1e-3).fsr_code;
    EXPECT_GT(code, prev);
    prev = code;
  }
  EXPECT_GT(s.frame().fsr_voltage_v, 4.8);  // saturated under body weight
}

TEST(SeaSensors, VelocitiesFromCh5EstimatorsLagFiveSamples) {
  // 1 Hz gait-like motion: nut 20 mm, spring deflection 2 mm amplitude. Both ch. 5 paths
  // (difference->mean, mean->difference, N = 10 at 1 kHz) delay the velocity by 5 samples:
  // error amplitude ~ v_amp * w * 5 ms, plus pot noise differentiated over the window.
  auto p = sea_realistic_preset();
  SeaSensors s(p.sensors, p.plant.screw.lead_m);
  const double w = 2.0 * kPi, dt = 1e-3, a1 = 0.02, ad = 0.002;
  double e1 = 0.0, e2 = 0.0, e1_lag = 0.0;
  int n = 0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * dt;
    const double x1 = a1 * std::sin(w * t), d = ad * std::sin(w * t + 1.0);
    const double v1 = a1 * w * std::cos(w * t), v2 = v1 + ad * w * std::cos(w * t + 1.0);
    const auto& f = s.sample(truth_at(x1, x1 + d, v1, v2), 0.0, dt);
    if (k > 100) {
      e1 += std::pow(f.transmission_velocity_mps - v1, 2);
      e2 += std::pow(f.heel_velocity_mps - v2, 2);
      e1_lag += std::pow(f.transmission_velocity_mps - a1 * w * std::cos(w * (t - 5 * dt)), 2);
      ++n;
    }
  }
  const double rms1 = std::sqrt(e1 / n), rms2 = std::sqrt(e2 / n);
  const double lag_rms = a1 * w * w * 5 * dt / std::sqrt(2.0);  // 2.8 mm/s
  EXPECT_NEAR(rms1, lag_rms, 0.1 * lag_rms);
  EXPECT_LT(std::sqrt(e1_lag / n), 1e-4);  // it is a pure 5-sample delay (+ quantisation)
  // Heel: the same lag plus 2 mV pot noise -> 20 um -> sqrt(2)*20 um / (10 ms) = 2.8 mm/s.
  EXPECT_LT(rms2, 2.0 * lag_rms + 4e-3);
}

TEST(SeaSensors, DeterministicForSeedAndResettable) {
  auto p = sea_realistic_preset();
  SeaSensors a(p.sensors, 0.002), b(p.sensors, 0.002);
  p.sensors.seed = 2;
  SeaSensors c(p.sensors, 0.002);
  bool differs = false;
  std::uint32_t first_pot = 0;
  for (int k = 0; k < 200; ++k) {
    const auto t = truth_at(1e-3 * std::sin(0.01 * k), 2e-3, 0.0, 0.0, 1.0);
    const auto fa = a.sample(t, 5.0, 1e-3);
    const auto fb = b.sample(t, 5.0, 1e-3);
    const auto fc = c.sample(t, 5.0, 1e-3);
    if (k == 0) first_pot = fa.pot_code;
    EXPECT_EQ(fa.pot_code, fb.pot_code);
    EXPECT_EQ(fa.fsr_code, fb.fsr_code);
    EXPECT_EQ(fa.current_code, fb.current_code);
    EXPECT_EQ(fa.heel_velocity_mps, fb.heel_velocity_mps);
    differs |= fa.pot_code != fc.pot_code || fa.current_code != fc.current_code;
  }
  EXPECT_TRUE(differs);
  a.reset();
  EXPECT_EQ(a.sample(truth_at(0.0, 2e-3, 0.0, 0.0, 1.0), 5.0, 1e-3).pot_code, first_pot);
}
