#include <gtest/gtest.h>

#include <cmath>

#include "talus/gait/ankle_reference.hpp"

using namespace talus::gait;

namespace {
struct Extremum {
  double phase, value;
};
// Local extremum of the fitted angle nearest to `guess` (scan at 1e-4 resolution).
Extremum extremum_near(double lo, double hi, bool maximum) {
  Extremum best{lo, ankle_angle_deg(lo)};
  for (double p = lo; p <= hi; p += 1e-4) {
    const double v = ankle_angle_deg(p);
    if (maximum ? v > best.value : v < best.value) best = {p, v};
  }
  return best;
}
}  // namespace

TEST(AnkleReference, ExtremesMatchThesisGait) {
  // Thesis Sec. 2.1 / Fig. 2.1: plantarflexion ~8 deg after heel strike, dorsiflexion ~13 deg
  // before heel-off, ~20 deg plantarflexion at push-off; Fig. 6.1 timing.
  const auto a = extremum_near(0.0, 0.2, false);
  const auto b = extremum_near(0.3, 0.55, true);
  const auto c = extremum_near(0.55, 0.75, false);
  EXPECT_NEAR(a.value, -7.6, 0.5);
  EXPECT_NEAR(a.phase, 0.07, 0.01);
  EXPECT_NEAR(b.value, 13.7, 0.3);
  EXPECT_NEAR(b.phase, 0.45, 0.01);
  EXPECT_NEAR(c.value, -19.9, 0.3);
  EXPECT_NEAR(c.phase, 0.63, 0.01);
}

TEST(AnkleReference, PeriodicInPhase) {
  EXPECT_NEAR(ankle_angle_deg(0.0), ankle_angle_deg(1.0), 1e-9);
  const auto d0 = ankle_angle_deg_phase_derivs(0.0);
  const auto d1 = ankle_angle_deg_phase_derivs(1.0);
  for (int n = 0; n < 5; ++n) EXPECT_NEAR(d0[n], d1[n], 1e-9 * (1.0 + std::abs(d0[n])));
}

TEST(AnkleReference, HeelPositionFromDegrees) {
  // z = -0.086 sin(theta deg): dorsiflexion 13.7 deg lowers the heel by ~20 mm.
  const double p = 0.4487;
  const auto h = heel_reference(p, 1.0);
  EXPECT_NEAR(h.z_m, -0.086 * std::sin(ankle_angle_deg(p) * M_PI / 180.0), 1e-15);
  EXPECT_NEAR(h.z_m, -0.0204, 3e-4);
}

// Central differences of the (k-1)-th derivative against the analytic k-th, in time.
class HeelDerivatives : public ::testing::TestWithParam<double> {};

TEST_P(HeelDerivatives, MatchFiniteDifferences) {
  const double period = GetParam();
  const double h = 1e-5 * period;  // time step for the difference
  for (double p = 0.013; p < 1.0; p += 0.0371) {
    const double t = p * period;
    const auto f = [&](double tt) { return heel_reference(tt / period, period); };
    const auto c = f(t), up = f(t + h), dn = f(t - h);
    const double fd1 = (up.z_m - dn.z_m) / (2 * h);
    const double fd2 = (up.dz_mps - dn.dz_mps) / (2 * h);
    const double fd3 = (up.d2z_mps2 - dn.d2z_mps2) / (2 * h);
    const double fd4 = (up.d3z_mps3 - dn.d3z_mps3) / (2 * h);
    // Relative tolerance against the derivative's scale over the stride.
    EXPECT_NEAR(c.dz_mps, fd1, 1e-6 * 1.0 / period) << "p=" << p;
    EXPECT_NEAR(c.d2z_mps2, fd2, 1e-6 * 20.0 / (period * period)) << "p=" << p;
    EXPECT_NEAR(c.d3z_mps3, fd3, 1e-6 * 800.0 / std::pow(period, 3)) << "p=" << p;
    EXPECT_NEAR(c.d4z_mps4, fd4, 1e-6 * 4e4 / std::pow(period, 4)) << "p=" << p;
    // And the angle itself: theta' from theta by differences.
    const auto a = ankle_reference(p, period), au = ankle_reference(p + h / period, period),
               ad = ankle_reference(p - h / period, period);
    EXPECT_NEAR(a.theta_rad[1], (au.theta_rad[0] - ad.theta_rad[0]) / (2 * h), 1e-6 * 10 / period);
    EXPECT_NEAR(a.theta_rad[4], (au.theta_rad[3] - ad.theta_rad[3]) / (2 * h), 1e-6 * 1e5 / std::pow(period, 4));
  }
}
INSTANTIATE_TEST_SUITE_P(Periods, HeelDerivatives, ::testing::Values(1.0, 0.7, 1.0 / 0.6));

TEST(AnkleReference, DerivativesScaleWithStridePeriod) {
  const auto a = heel_reference(0.3, 1.0);
  const auto b = heel_reference(0.3, 0.5);
  EXPECT_DOUBLE_EQ(a.z_m, b.z_m);
  EXPECT_NEAR(b.dz_mps, 2 * a.dz_mps, 1e-12);
  EXPECT_NEAR(b.d2z_mps2, 4 * a.d2z_mps2, 1e-9);
  EXPECT_NEAR(b.d3z_mps3, 8 * a.d3z_mps3, 1e-7);
  EXPECT_NEAR(b.d4z_mps4, 16 * a.d4z_mps4, 1e-5);
}

TEST(AnkleReference, ThesisPrintedFormAgreesUpToThirdDerivativeAtOneSecond) {
  // Appendix C is exact at T = 1 s up to the 3rd derivative; its 4th has flipped correction signs.
  double max_rel4 = 0.0;
  for (double p = 0.0; p < 1.0; p += 0.01) {
    const auto e = heel_reference(p, 1.0);
    const auto m = heel_reference_thesis_printed(p);
    EXPECT_NEAR(e.z_m, m.z_m, 1e-15);
    EXPECT_NEAR(e.dz_mps, m.dz_mps, 1e-13);
    EXPECT_NEAR(e.d2z_mps2, m.d2z_mps2, 1e-11);
    EXPECT_NEAR(e.d3z_mps3, m.d3z_mps3, 1e-9);
    max_rel4 = std::max(max_rel4, std::abs(e.d4z_mps4 - m.d4z_mps4));
  }
  EXPECT_GT(max_rel4, 1.0);  // the printed 4th derivative really differs (m/s^4)
}
