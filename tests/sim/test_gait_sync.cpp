// Sec. 6.2 pipeline on the thesis plant: heel strike from the arch FSR, stride period from the
// last two strikes, phase from time since heel strike; 58 kg subject, 0.6 / 0.8 / 1.0 Hz.
#include <gtest/gtest.h>

#include "sim_test_util.hpp"

using namespace talus::simrun;
namespace msg = talus::msg;

namespace {
RunConfig fsr_config(msg::ControlLaw law, double freq_hz) {
  RunConfig c;
  c.controller.law = law;
  c.world.plant = PlantKind::kThesis;
  c.controller.reference.source = talus::controller::ReferenceSource::Fsr;
  c.world.weight_kg = 58;
  c.world.strides = talus::gait::StrideSchedule::constant(1.0 / freq_hz);
  c.cycles = 12;
  c.warmup_strides = 2;
  c.controller.control_period_s = 1e-4;  // coarser than Appendix C: the synchronisation, not the step, is under test
  c.world.start_at_rest = true;
  c.controller.adaptive.blend_time_s = 0.2;
  return c;
}
}  // namespace

class GaitSync : public ::testing::TestWithParam<double> {};

TEST_P(GaitSync, BothLawsTrackWithFsrReference) {
  const double f = GetParam();
  const auto a = run(fsr_config(msg::LAW_ADAPTIVE_BACKSTEPPING, f));
  const auto p = run(fsr_config(msg::LAW_PID, f));
  ASSERT_TRUE(a.ok) << a.failure;
  ASSERT_TRUE(p.ok) << p.failure;
  EXPECT_EQ(a.heel_strikes_detected, 12);
  EXPECT_NEAR(a.final_period_estimate_s, 1.0 / f, 0.01 / f);
  EXPECT_LT(a.rms_m, 3e-3);
  EXPECT_GE(p.rms_m / a.rms_m, 1.8);
  std::printf("  %.1f Hz  RMS adaptive %.3f mm  PID %.3f mm\n", f, a.rms_m * 1e3, p.rms_m * 1e3);
  RecordProperty("rms_adaptive_mm", std::to_string(a.rms_m * 1e3));
  RecordProperty("rms_pid_mm", std::to_string(p.rms_m * 1e3));
}
INSTANTIATE_TEST_SUITE_P(StrideFrequencies, GaitSync, ::testing::Values(0.6, 0.8, 1.0));

TEST(GaitSync, StrideChangeIsFollowedWithinTwoStrides) {
  auto c = fsr_config(msg::LAW_ADAPTIVE_BACKSTEPPING, 1.0);
  c.world.strides = talus::gait::StrideSchedule{{1.0, 1.0, 1.0, 1.0, 0.8}, false};  // 1.0 Hz -> 1.25 Hz
  c.cycles = 10;
  const auto r = run(c);
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_NEAR(r.final_period_estimate_s, 0.8, 0.008);
  // Strides after the change (index >= 6: two strides to adapt) track as well as before it.
  double before = 0, after = 0;
  for (int k = 2; k < 4; ++k) before = std::max(before, r.strides[static_cast<std::size_t>(k)].rms_m);
  for (int k = 6; k < r.cycles; ++k) after = std::max(after, r.strides[static_cast<std::size_t>(k)].rms_m);
  EXPECT_LT(after, 1.3 * before);
}
