#include <gtest/gtest.h>

#include <cmath>

#include "talus/laws/step_reference.hpp"

using namespace talus::laws;

TEST(StepReference, StepAndMetricsOfSecondOrderResponse) {
  StepReferenceParams p{0.0, 0.02, 0.1};
  EXPECT_EQ(step_reference(p, 0.05).z_m, 0.0);
  EXPECT_EQ(step_reference(p, 0.1).z_m, 0.02);
  // y = A (1 - e^{-zw t}(cos wd t + zw/wd sin wd t)): overshoot exp(-pi z / sqrt(1-z^2)).
  const double zeta = 0.4, wn = 60.0, wd = wn * std::sqrt(1 - zeta * zeta);
  StepMetricsState s;
  double y = 0;
  for (int i = 0; i <= 100000; ++i) {
    const double t = i * 1e-5;
    const double tau = t - p.step_time_s;
    y = tau < 0 ? 0.0
                : p.amplitude_m *
                      (1 - std::exp(-zeta * wn * tau) * (std::cos(wd * tau) + zeta * wn / wd * std::sin(wd * tau)));
    step_metrics_update(p, s, t, y);
  }
  const auto m = step_metrics_result(p, s, y);
  EXPECT_NEAR(m.overshoot_pct, 100 * std::exp(-M_PI * zeta / std::sqrt(1 - zeta * zeta)), 1e-3);
  // 5 % settling of this response: find by brute force on the analytic envelope crossing.
  double ts = 0;
  for (double tau = 0; tau < 0.9; tau += 1e-5) {
    const double yy = 1 - std::exp(-zeta * wn * tau) * (std::cos(wd * tau) + zeta * wn / wd * std::sin(wd * tau));
    if (std::abs(yy - 1) > 0.05) ts = tau;
  }
  EXPECT_NEAR(m.settling_time_s, ts, 2e-5);
  EXPECT_TRUE(m.settled);
}
