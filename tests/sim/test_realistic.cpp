// Realistic plant (talus_plant `realistic` preset: RE 40 behind the drive's current loop with
// back-EMF and 24 V / 5 A limits, ball screw, friction, end stops, quantised noisy sensors with
// the ch. 5 filters), 58 kg subject, FSR-synchronised reference, 10 kHz control, 30 strides
// after 2 warm-up strides at 0.6 / 0.8 / 1.0 Hz.
//
// The laws keep the thesis model (m1 = 0.5 kg); the reflected rotor/screw inertia (~183 kg) and the
// 0.25 m/s back-EMF speed limit make the reference physically unreachable (it needs up to 0.53 m/s
// and 12.5 m/s^2), so both laws run saturated. What is tested is stability: no fault, no
// non-finite state, no divergence, synchronisation intact, and no growth of the error.
#include <gtest/gtest.h>

#include <numeric>

#include "sim_test_util.hpp"

using namespace talus::simrun;
namespace msg = talus::msg;

namespace {
RunConfig realistic(msg::ControlLaw law, double freq_hz) {
  RunConfig c;
  c.controller.law = law;
  c.world.plant = PlantKind::kRealistic;
  c.controller.reference.source = talus::controller::ReferenceSource::Fsr;
  c.world.weight_kg = 58;
  c.world.strides = talus::gait::StrideSchedule::constant(1.0 / freq_hz);
  c.cycles = 32;
  c.warmup_strides = 2;
  c.controller.control_period_s = 1e-4;
  c.world.start_at_rest = true;
  c.world.seed = 11;
  c.controller.adaptive.blend_time_s = 0.2;
  c.controller.adaptive.force_fault_n = 1e12;  // the saturated law asks for > 20 kN (talus_adaptive's default limit)
  return c;
}

double mean_rms(const RunResult& r, int from, int to) {
  double s = 0;
  for (int k = from; k < to; ++k) s += r.strides[static_cast<std::size_t>(k)].rms_m;
  return s / (to - from);
}
}  // namespace

struct RealisticCase {
  msg::ControlLaw law;
  double freq_hz;
};

class Realistic : public ::testing::TestWithParam<RealisticCase> {};

TEST_P(Realistic, StableOver30Strides) {
  const auto pc = GetParam();
  const auto r = run(realistic(pc.law, pc.freq_hz));
  ASSERT_TRUE(r.ok) << r.failure;
  ASSERT_EQ(r.cycles, 32);
  EXPECT_GE(r.heel_strikes_detected, 31);
  EXPECT_NEAR(r.final_period_estimate_s, 1.0 / pc.freq_hz, 0.01 / pc.freq_hz);
  // Bounded (the heel range is -21 ... +34 mm) and not growing over the 30 strides.
  EXPECT_LT(r.norminf_m, 0.06);
  EXPECT_LT(mean_rms(r, 22, 32), 1.25 * mean_rms(r, 2, 12));
  std::printf("  %-8s %.1f Hz: RMS %.2f mm over 30 strides, max %.1f mm, saturated %.0f %%\n",
              talus::controller::law_name(pc.law), pc.freq_hz, r.rms_m * 1e3, r.norminf_m * 1e3,
              100 * r.saturated_fraction);
  RecordProperty("rms_mm", std::to_string(r.rms_m * 1e3));
  RecordProperty("saturated_fraction", std::to_string(r.saturated_fraction));
}

INSTANTIATE_TEST_SUITE_P(Treadmill, Realistic,
                         ::testing::Values(RealisticCase{msg::LAW_ADAPTIVE_BACKSTEPPING, 0.6},
                                           RealisticCase{msg::LAW_ADAPTIVE_BACKSTEPPING, 0.8},
                                           RealisticCase{msg::LAW_ADAPTIVE_BACKSTEPPING, 1.0},
                                           RealisticCase{msg::LAW_PID, 0.6}, RealisticCase{msg::LAW_PID, 0.8},
                                           RealisticCase{msg::LAW_PID, 1.0}),
                         [](const ::testing::TestParamInfo<RealisticCase>& i) {
                           return std::string(talus::controller::law_name(i.param.law)) + "_" +
                                  std::to_string(static_cast<int>(i.param.freq_hz * 10)) + "dHz";
                         });

TEST(Realistic, DeterministicForSeed) {
  auto c = realistic(msg::LAW_PID, 1.0);
  c.cycles = 3;
  const auto a = run(c), b = run(c);
  EXPECT_EQ(a.norm2, b.norm2);
  EXPECT_EQ(a.norminf_m, b.norminf_m);
  c.world.seed = 12;
  const auto d = run(c);
  EXPECT_NE(a.norm2, d.norm2);  // sensor noise stream changed
}
