// The stride plan's heel offset (stride_plan.hpp): a Fourier series in the gait phase, fitted by
// least squares on one stride's grid, with its time derivatives on a stride of period T.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "talus/laws/stride_plan.hpp"

using namespace talus::laws;

namespace {
constexpr double kTwoPi = 6.283185307179586;

StridePlan known_plan() {
  StridePlan p;
  p.enabled = true;
  p.harmonics = 3;
  const double c[7] = {1e-4, 2e-3, -1e-3, 5e-4, 3e-4, 0.0, -2e-4};
  for (int i = 0; i < 7; ++i) p.coefficients[i] = c[i];
  return p;
}

double series(const StridePlan& p, double phase) {
  double v = p.coefficients[0];
  for (int j = 1; j <= p.harmonics; ++j)
    v +=
        p.coefficients[2 * j - 1] * std::cos(kTwoPi * j * phase) + p.coefficients[2 * j] * std::sin(kTwoPi * j * phase);
  return v;
}
}  // namespace

TEST(StridePlan, FitRecoversASeriesFromOneStridesGrid) {
  const StridePlan truth = known_plan();
  const int n = 746;
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = series(truth, static_cast<double>(i) / n);
  StridePlan fit;
  ASSERT_TRUE(fit_stride_plan(fit, v.data(), n, 10));
  EXPECT_EQ(fit.harmonics, 10);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(fit.coefficients[i], truth.coefficients[i], 1e-12) << i;
  for (int i = 7; i < 21; ++i) EXPECT_NEAR(fit.coefficients[i], 0.0, 1e-12) << i;
}

TEST(StridePlan, OffsetAndItsTimeDerivativesOnAStrideOfPeriodT) {
  // d^k delta / dt^k against central differences of the value (and of each derivative) in time.
  const StridePlan p = known_plan();
  const double T = 1.4925, h = 1e-5;
  for (double t : {0.0, 0.1, 0.37, 0.9, 1.4}) {
    const auto at = [&](double s) { return stride_plan_offset(p, s / T, T); };
    const HeelReference d = at(t), lo = at(t - h), hi = at(t + h);
    EXPECT_NEAR(d.z_m, series(p, t / T), 1e-15);
    EXPECT_NEAR(d.dz_mps, (hi.z_m - lo.z_m) / (2 * h), 1e-6 * std::abs(d.dz_mps) + 1e-9) << t;
    EXPECT_NEAR(d.d2z_mps2, (hi.dz_mps - lo.dz_mps) / (2 * h), 1e-6 * std::abs(d.d2z_mps2) + 1e-7) << t;
    EXPECT_NEAR(d.d3z_mps3, (hi.d2z_mps2 - lo.d2z_mps2) / (2 * h), 1e-6 * std::abs(d.d3z_mps3) + 1e-5) << t;
    EXPECT_NEAR(d.d4z_mps4, (hi.d3z_mps3 - lo.d3z_mps3) / (2 * h), 1e-6 * std::abs(d.d4z_mps4) + 1e-3) << t;
  }
  // Periodic in the phase: a phase of 1.3 is the phase 0.3.
  EXPECT_NEAR(stride_plan_offset(p, 1.3, T).d3z_mps3, stride_plan_offset(p, 0.3, T).d3z_mps3, 1e-9);
}

TEST(StridePlan, DisabledOrWithoutAPeriodItLeavesTheReferenceAlone) {
  StridePlan p = known_plan();
  const HeelReference r{0.01, 0.1, 1.0, 10.0, 100.0};
  const HeelReference with = apply_stride_plan(p, r, 0.2, 1.5);
  EXPECT_NE(with.z_m, r.z_m);
  const HeelReference no_period = apply_stride_plan(p, r, 0.2, 0.0);  // the phase is not known yet
  EXPECT_EQ(no_period.z_m, r.z_m);
  EXPECT_EQ(no_period.d4z_mps4, r.d4z_mps4);
  p.enabled = false;
  const HeelReference off = apply_stride_plan(p, r, 0.2, 1.5);
  EXPECT_EQ(off.z_m, r.z_m);
  EXPECT_EQ(off.dz_mps, r.dz_mps);
}

TEST(StridePlan, FitRefusesWhatItCannotFit) {
  StridePlan p;
  std::vector<double> v(100, 1e-3);
  EXPECT_FALSE(fit_stride_plan(p, v.data(), 100, 50));  // J must stay below n / 2
  EXPECT_FALSE(fit_stride_plan(p, v.data(), 100, kMaxPlanHarmonics + 1));
  EXPECT_FALSE(fit_stride_plan(p, v.data(), 3, 1));
  v[7] = std::nan("");
  EXPECT_FALSE(fit_stride_plan(p, v.data(), 100, 10));
}
