// The gains shipped in config/controller.yaml on the realistic plant at the product's 1 kHz control
// period (docs/controllers.md sec. 7, "Realistic plant at 1 kHz"): RE 40 behind the drive's PI
// current loop with 24 V / 5 A, 2 mm screw (~168 kg reflected at the nut), friction, end stops,
// quantised noisy sensors with the ch. 5 velocity filters; FSR-synchronised reference; the
// bench world without the wearer layer (80 kg, orthosis carries grf_scale = 0.2 of the ankle-moment
// disturbance; the demo's world until issue 18 walked the subject); 2 warm-up + 10 strides at 0.6 / 0.8 / 1.0 Hz,
// both laws.
//
// Checked: no law fault / divergence; the heel stays inside the end stops (touching the lower one,
// which the reference itself comes within 0.4 mm of, is allowed up to 0.5 mm = 500 N of stop force,
// i.e. resting on it, not hitting it); the supervisor's limits keep a margin (spring potentiometer
// range, motor current, ankle velocity); RMS and saturated fraction below bounds.
//
// RMS bounds: ~1.3x the values measured with these gains (seed 1: adaptive 1.88 / 3.16 / 5.59 mm,
// PID 3.25 / 4.62 / 6.85 mm; other noise seeds move them by < 2 %). The thesis gains give 10-15 mm
// on the same world (PID, ~100 % saturated) or fault within 3 ms (adaptive), so a regression to
// them fails. The non-causal optimum with the 5 A / 24 V actuator is 0.28 / 1.40 / 2.47 mm.
// Saturation bounds: the reference's own inertial feed-forward already needs more than the 427 N
// of 5 A during 14 / 32 / 45 % of the stride; the bounds allow ~8 points above the measured values.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

#include "talus/adaptive/backstepping_law.hpp"
#include "talus/laws/two_loop_pid.hpp"

#include "talus/simrun/run.hpp"
#include "talus/simrun/run_config.hpp"

using namespace talus::simrun;
namespace msg = talus::msg;

namespace {

constexpr double kHeelMinStopM = -0.0207;  // config/plant/sim-sea.yaml end_stops (thesis 3.2 ROM)
constexpr double kHeelMaxStopM = 0.0338;
constexpr double kStopToleranceM = 0.0005;
constexpr double kPotRangeM = 0.025;        // supervisor trips when the spring pot saturates
constexpr double kMotorContinuousA = 5.77;  // RE 40 nominal current (supervisor I2t limit)
constexpr double kDemoGrfScale = 0.2;       // recommended bridge.yaml sim_sea.disturbance_scale

RunConfig demo_world(msg::ControlLaw law, double freq_hz) {
  RunConfig c;
  apply_controller_file(std::string(TALUS_SOURCE_DIR) + "/config/controller.yaml", c);
  c.controller.law = law;
  c.world.plant = PlantKind::kRealistic;
  c.controller.reference.source = talus::controller::ReferenceSource::Fsr;
  c.world.weight_kg = 80.0;
  c.world.grf_scale = kDemoGrfScale;
  c.world.strides = talus::gait::StrideSchedule::constant(1.0 / freq_hz);
  c.cycles = 12;
  c.warmup_strides = 2;
  c.world.start_at_rest = true;
  c.world.seed = 1;
  c.world.layers.wearer = 0;  // the orthosis alone: this world is the one without the wearer (docs sec. 7)
  return c;
}

double max_error_after_warmup(const RunResult& r, int warmup) {
  double m = 0.0;
  for (std::size_t k = static_cast<std::size_t>(warmup); k < r.strides.size(); ++k)
    m = std::max(m, r.strides[k].max_abs_m);
  return m;
}

struct Case {
  msg::ControlLaw law;
  double freq_hz;
  double rms_bound_m;
  double saturated_bound;
};

std::string case_name(const ::testing::TestParamInfo<Case>& i) {
  return std::string(talus::controller::law_name(i.param.law)) + "_" +
         std::to_string(static_cast<int>(i.param.freq_hz * 10 + 0.5)) + "dHz";
}

}  // namespace

TEST(Realistic1kHz, ConfigIsTheOneKilohertzDesign) {
  const auto c = demo_world(msg::LAW_ADAPTIVE_BACKSTEPPING, 1.0);
  EXPECT_DOUBLE_EQ(c.controller.control_period_s, 1e-3);
  EXPECT_GT(c.controller.model.reflected_mass_kg, 100.0);               // honest transmission model (eta J (2 pi/p)^2)
  EXPECT_GT(c.controller.adaptive.gains.x_damping_ratio, 0.0);          // the adaptive gains are controller.yaml's
  EXPECT_EQ(c.controller.pid.form, talus::laws::PidForm::kConsistent);  // the printed prefactor needs m1 = 0.5 kg
}

// x_damping_ratio / outer_damping_ratio: eig(A+BK) = -zeta wn +- j wn sqrt(1-zeta^2) with
// wn = sqrt(k/m2), i.e. K1 = 0 (heel stiffness left alone) and K2 = -2 zeta wn.
TEST(Realistic1kHz, DampedHeelModePlacement) {
  const auto c = demo_world(msg::LAW_ADAPTIVE_BACKSTEPPING, 1.0);
  const auto p = talus::controller::adaptive_params(c.controller);  // as talus-controller builds the law
  const talus::adaptive::AdaptiveBacksteppingLaw law(p);
  const double wn = std::sqrt(p.plant.a3()), zeta = p.gains.x_damping_ratio;
  EXPECT_NEAR(law.K()(0), 0.0, 1e-9 * p.plant.a3());
  EXPECT_NEAR(law.K()(1), -2.0 * zeta * wn, 1e-9);
  const Eigen::Vector2cd ev = law.Ac().eigenvalues();
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(ev(i).real(), -zeta * wn, 1e-6);
    EXPECT_NEAR(std::abs(ev(i)), wn, 1e-6);
  }
  const auto pp = talus::controller::pid_params(c.controller);
  EXPECT_EQ(pp.model.m1_kg, p.plant.m1_kg);
  const auto g = talus::laws::design_two_loop_pid(pp);
  EXPECT_NEAR(g.k1, 0.0, 1e-9 * g.a3);
  EXPECT_NEAR(g.k2, -2.0 * pp.outer_damping_ratio * std::sqrt(g.a3), 1e-9);
}

class Realistic1kHz : public ::testing::TestWithParam<Case> {};

TEST_P(Realistic1kHz, DemoWorldTracksWithinActuatorLimits) {
  const auto pc = GetParam();
  const auto c = demo_world(pc.law, pc.freq_hz);
  const auto r = run(c);
  ASSERT_TRUE(r.ok) << r.failure;
  ASSERT_EQ(r.cycles, 12);
  EXPECT_GE(r.heel_strikes_detected, 11);

  EXPECT_GE(r.heel_min_m, kHeelMinStopM - kStopToleranceM);
  EXPECT_LE(r.heel_max_m, kHeelMaxStopM);
  EXPECT_LT(r.max_deflection_m, 0.6 * kPotRangeM);
  EXPECT_LT(r.max_motor_current_a, kMotorContinuousA);
  EXPECT_LT(r.max_heel_speed_mps, 0.086 * 15.0 * 0.5);  // supervisor: 15 rad/s at the 0.086 m lever

  EXPECT_LT(r.rms_m, pc.rms_bound_m);
  EXPECT_LT(r.saturated_fraction, pc.saturated_bound);
  EXPECT_LT(max_error_after_warmup(r, c.warmup_strides), 0.03);
  std::printf("  %-8s %.1f Hz: RMS %.2f mm, max %.1f mm, saturated %.0f %%, heel %.1f..%.1f mm, |i| %.2f A\n",
              talus::controller::law_name(pc.law), pc.freq_hz, r.rms_m * 1e3,
              max_error_after_warmup(r, c.warmup_strides) * 1e3, 100 * r.saturated_fraction, r.heel_min_m * 1e3,
              r.heel_max_m * 1e3, r.max_motor_current_a);
  RecordProperty("rms_mm", std::to_string(r.rms_m * 1e3));
  RecordProperty("saturated_fraction", std::to_string(r.saturated_fraction));
}

INSTANTIATE_TEST_SUITE_P(ShippedGains, Realistic1kHz,
                         ::testing::Values(Case{msg::LAW_ADAPTIVE_BACKSTEPPING, 0.6, 2.5e-3, 0.20},
                                           Case{msg::LAW_ADAPTIVE_BACKSTEPPING, 0.8, 4.0e-3, 0.42},
                                           Case{msg::LAW_ADAPTIVE_BACKSTEPPING, 1.0, 7.0e-3, 0.62},
                                           Case{msg::LAW_PID, 0.6, 4.2e-3, 0.28}, Case{msg::LAW_PID, 0.8, 6.0e-3, 0.42},
                                           Case{msg::LAW_PID, 1.0, 8.5e-3, 0.64}),
                         case_name);

// Over DDS a late answer is applied one or two periods later (bridge: commands up to 3 samples old
// are used). The design keeps working with 2 ms of extra delay.
TEST(Realistic1kHz, ToleratesTwoPeriodsOfExtraDelay) {
  for (const msg::ControlLaw law : {msg::LAW_ADAPTIVE_BACKSTEPPING, msg::LAW_PID}) {
    auto c = demo_world(law, 1.0);
    c.actuator_delay_ticks = 2;
    const auto r = run(c);
    ASSERT_TRUE(r.ok) << talus::controller::law_name(law) << ": " << r.failure;
    EXPECT_GE(r.heel_min_m, kHeelMinStopM - kStopToleranceM) << talus::controller::law_name(law);
    EXPECT_LE(r.heel_max_m, kHeelMaxStopM) << talus::controller::law_name(law);
    EXPECT_LT(r.rms_m, law == msg::LAW_ADAPTIVE_BACKSTEPPING ? 7.0e-3 : 8.5e-3) << talus::controller::law_name(law);
  }
}
