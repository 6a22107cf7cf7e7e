#include <gtest/gtest.h>

#include <cmath>

#include "talus/gait/disturbance.hpp"

using namespace talus::gait;

// Appendix C lines 46-50 and 107-114 transcribed literally (with a correct cycle count).
static double matlab_d(double t, double stride, double weight, int cycle) {
  const double cog[12] = {0.466224305239823, 5.23598775598299,  -0.041046266444951, 0.204665281262301,
                          20.943951023932,   -2.72704287741529, 0.0801005769710066, 31.4159265358979,
                          -2.02039314975654, 0.562893746515834, 10.471975511966,    2.89384616946423};
  const double grfconst = 1;
  const double x = (t - stride * cycle) / stride;
  if ((t - cycle * stride) <= 0.6 * stride) {
    return (grfconst * weight / -0.086) *
           (cog[0] * std::sin(cog[1] * x + cog[2]) + cog[3] * std::sin(cog[4] * x + cog[5]) +
            cog[6] * std::sin(cog[7] * x + cog[8]) + cog[9] * std::sin(cog[10] * x + cog[11]));
  }
  return 10;
}

TEST(GroundDisturbance, MatchesMatlabConstruction) {
  for (double weight : {80.0, 60.0}) {
    for (double stride : {1.0, 0.7}) {
      GroundDisturbanceParams p;
      p.weight_kg = weight;
      for (int cycle = 0; cycle < 3; ++cycle) {
        for (double x = 0.0; x < 1.0; x += 0.00731) {
          const double t = (cycle + x) * stride;
          EXPECT_NEAR(ground_disturbance_n(x, p), matlab_d(t, stride, weight, cycle), 1e-9)
              << "W=" << weight << " T=" << stride << " x=" << x;
        }
      }
    }
  }
}

TEST(GroundDisturbance, ShapeOfFigure42) {
  GroundDisturbanceParams p;  // 80 kg
  double min_d = 1e9, min_phase = 0, max_stance = -1e9;
  for (double x = 0; x <= 0.6; x += 1e-4) {
    const double d = ground_disturbance_n(x, p);
    if (d < min_d) {
      min_d = d;
      min_phase = x;
    }
    max_stance = std::max(max_stance, d);
  }
  EXPECT_NEAR(min_d, -80 * 1.0767 / 0.086, 2.0);  // ~ -1002 N at 49 %
  EXPECT_NEAR(min_phase, 0.49, 0.01);
  EXPECT_NEAR(max_stance, 80 * 0.298 / 0.086, 2.0);  // small upward load just after heel strike
  EXPECT_DOUBLE_EQ(ground_disturbance_n(0.61, p), 10.0);
  EXPECT_DOUBLE_EQ(ground_disturbance_n(0.99, p), 10.0);
  // Scales with body mass in stance only.
  GroundDisturbanceParams q = p;
  q.weight_kg = 60;
  EXPECT_NEAR(ground_disturbance_n(0.3, q), 0.75 * ground_disturbance_n(0.3, p), 1e-9);
  EXPECT_DOUBLE_EQ(ground_disturbance_n(0.8, q), 10.0);
}
