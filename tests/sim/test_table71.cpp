// Table 7.1 acceptance: adaptive (talus_adaptive) and PID on the thesis plant, dt = 1e-5 s.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_test_util.hpp"

using namespace talus::simrun;
namespace msg = talus::msg;
using talus::simrun::testutil::table71;

TEST(Table71, AdaptiveMaxNormWithin15PercentOfThesis) {
  for (const auto& r : table71()) {
    if (r.c.number > 4) continue;
    ASSERT_TRUE(r.adaptive.computed);
    ASSERT_TRUE(r.adaptive.ok) << "case " << r.c.number << ": " << r.adaptive.failure;
    const double thesis = r.thesis.adaptive_norminf_m;  // 7 / 5 / 7 / 5 mm
    EXPECT_NEAR(r.adaptive.norminf_m, thesis, 0.15 * thesis) << "case " << r.c.number;
    RecordProperty("case" + std::to_string(r.c.number) + "_adaptive_norminf_mm",
                   std::to_string(r.adaptive.norminf_m * 1e3));
  }
}

TEST(Table71, AdaptiveNorm2CloseToThesis) {
  for (const auto& r : table71()) {
    if (r.c.number > 4) continue;
    EXPECT_NEAR(r.adaptive.norm2, r.thesis.adaptive_norm2, 0.05 * r.thesis.adaptive_norm2) << "case " << r.c.number;
    RecordProperty("case" + std::to_string(r.c.number) + "_adaptive_norm2", std::to_string(r.adaptive.norm2));
  }
}

TEST(Table71, PidWorseThanAdaptiveBy1p8OnAllCases) {
  ASSERT_EQ(table71().size(), 8u);
  for (const auto& r : table71()) {
    ASSERT_TRUE(r.adaptive.ok && r.pid.ok) << "case " << r.c.number;
    EXPECT_GE(r.pid.norm2 / r.adaptive.norm2, 1.8) << "case " << r.c.number;
    EXPECT_GE(r.pid.norminf_m / r.adaptive.norminf_m, 1.8) << "case " << r.c.number;
  }
}

TEST(Table71, Q2StableAndCloseToQ1) {
  const auto& t = table71();
  for (int n = 5; n <= 8; ++n) {
    const auto& q2 = t[static_cast<std::size_t>(n - 1)];
    const auto& q1 = t[static_cast<std::size_t>(n - 5)];
    ASSERT_EQ(q2.c.q, 2);
    ASSERT_TRUE(q2.adaptive.ok) << "case " << n << ": " << q2.adaptive.failure;
    EXPECT_NEAR(q2.adaptive.norminf_m, q1.adaptive.norminf_m, 0.05 * q1.adaptive.norminf_m) << "case " << n;
    EXPECT_NEAR(q2.adaptive.norm2, q1.adaptive.norm2, 0.05 * q1.adaptive.norm2) << "case " << n;
  }
}

TEST(Table71, ConclusionsHoldWithExactReferenceDerivatives) {
  // Appendix C differentiates with respect to t/T (wrong for T = 0.7 s); with exact time
  // derivatives the numbers move by < 4 % and the comparison is unchanged.
  const auto& exact = table71(false);
  const auto& printed = table71(true);
  for (std::size_t i = 0; i < exact.size(); ++i) {
    const auto& r = exact[i];
    ASSERT_TRUE(r.adaptive.ok && r.pid.ok) << "case " << r.c.number;
    EXPECT_GE(r.pid.norminf_m / r.adaptive.norminf_m, 1.8);
    EXPECT_GE(r.pid.norm2 / r.adaptive.norm2, 1.8);
    EXPECT_NEAR(r.adaptive.norminf_m, printed[i].adaptive.norminf_m, 0.04 * printed[i].adaptive.norminf_m);
    if (r.c.stride_s == 1.0) {  // identical at T = 1 s up to the 4th derivative's sign slip
      EXPECT_NEAR(r.adaptive.norm2, printed[i].adaptive.norm2, 0.002 * printed[i].adaptive.norm2);
    }
  }
}
