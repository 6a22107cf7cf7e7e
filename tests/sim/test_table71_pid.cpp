// Table 7.1, PID column, on the thesis plant preset at the thesis step dt = 1e-5 s (Appendix C).
#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_util.hpp"

using namespace talus::simrun;
namespace msg = talus::msg;

namespace {
LawNorms pid_case(int n, bool printed = true, PlantKind plant = PlantKind::kThesis) {
  TableOptions o;
  o.plant = plant;
  o.thesis_printed_derivatives = printed;
  const RunResult r = run(table61_config(kTable61[static_cast<std::size_t>(n - 1)], msg::LAW_PID, o));
  return LawNorms{true, r.ok, r.failure, r.norm2, r.norm2_last_cycle, r.norminf_m, r.rms_m, r.max_force_n};
}
}  // namespace

// The PID column is reproduced to the printed digits: this pins the reading of Appendix C
// (K = -place as in Appendix B, one-step-ahead "integral", printed prefactor and sign) and of
// the 2-norm (||e||_2 over the three cycles / 3).
TEST(Table71Pid, ReproducesThesisColumn) {
  for (int n = 1; n <= 4; ++n) {
    const auto p = pid_case(n);
    const auto t = thesis_table71(n);
    ASSERT_TRUE(p.ok) << p.failure;
    EXPECT_NEAR(p.norm2, t.pid_norm2, 0.015 * t.pid_norm2) << "case " << n;
    // Thesis max-norms are printed in whole millimetres.
    EXPECT_NEAR(p.norminf_m, t.pid_norminf_m, 0.6e-3) << "case " << n;
    RecordProperty("case" + std::to_string(n) + "_pid_norm2", std::to_string(p.norm2));
    RecordProperty("case" + std::to_string(n) + "_pid_norminf_mm", std::to_string(p.norminf_m * 1e3));
  }
}

TEST(Table71Pid, NormsScaleWithSubjectWeight) {
  // The error is the response to d, which is proportional to the weight in stance.
  const auto a = pid_case(1), b = pid_case(2);
  EXPECT_NEAR(b.norm2 / a.norm2, 60.0 / 80.0, 0.01);
  EXPECT_NEAR(b.norminf_m / a.norminf_m, 60.0 / 80.0, 0.01);
}

TEST(Table71Pid, AppendixCIntegratorMatchesRk4Preset) {
  // talus_plant's RK4 thesis preset and Appendix C's own semi-implicit Euler agree.
  const auto rk4 = pid_case(1);
  const auto euler = pid_case(1, true, PlantKind::kEuler);
  EXPECT_NEAR(euler.norm2, rk4.norm2, 0.005 * rk4.norm2);
  EXPECT_NEAR(euler.norminf_m, rk4.norminf_m, 0.005 * rk4.norminf_m);
}

TEST(Table71Pid, Norm2DefinitionIsOneThirdOfThreeCycles) {
  // With a periodic error, ||e||_2 over 3 cycles / 3 = ||e||_2 over one cycle / sqrt(3).
  const auto p = pid_case(1);
  EXPECT_NEAR(p.norm2 * std::sqrt(3.0), p.norm2_last_cycle, 0.01 * p.norm2_last_cycle);
}
