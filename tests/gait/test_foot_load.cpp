#include <gtest/gtest.h>

#include "talus/gait/foot_load.hpp"

using namespace talus::gait;

TEST(FootLoad, ConsistentWithPhase) {
  for (double p = 0; p < 1.0; p += 0.001) {
    const auto l = foot_loads(p);
    for (double v : {l.heel, l.arch, l.toe}) {
      EXPECT_GE(v, 0.0);
      EXPECT_LE(v, 1.0);
    }
    if (p >= 0.6) {  // swing: nothing on the ground
      EXPECT_EQ(l.heel + l.arch + l.toe, 0.0) << p;
    }
  }
  EXPECT_GT(foot_loads(0.01).heel, 0.3);  // heel first after initial contact
  EXPECT_EQ(foot_loads(0.01).toe, 0.0);
  EXPECT_DOUBLE_EQ(foot_loads(0.2).arch, 1.0);  // foot flat
  EXPECT_EQ(foot_loads(0.45).heel, 0.0);        // heel off before toe off
  EXPECT_GT(foot_loads(0.55).toe, 0.1);
}

TEST(FootLoad, ScalesWithStanceFraction) {
  FootLoadParams p;
  p.stance_fraction = 0.5;
  EXPECT_EQ(foot_loads(0.55, p).toe, 0.0);
  EXPECT_GT(foot_loads(0.45, p).toe, 0.0);
}
