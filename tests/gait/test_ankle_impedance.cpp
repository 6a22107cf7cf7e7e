// The wearer's ankle impedance schedule (gait::ankle_impedance): the literature values at their
// knots, low in swing, periodic and continuous.
#include <gtest/gtest.h>

#include <cmath>

#include "talus/gait/ankle_impedance.hpp"

using namespace talus::gait;

TEST(AnkleImpedance, LiteratureValuesAtTheirKnots) {
  const AnkleImpedanceParams p;
  // J. Med. Devices 12(1) 011010: 1.14 at 7 % of stance, 5.43 at 31 %; damping 0.016 ... 0.080.
  EXPECT_NEAR(ankle_impedance(0.042, p).stiffness_nm_per_rad_per_kg, 1.14, 1e-12);
  EXPECT_NEAR(ankle_impedance(0.186, p).stiffness_nm_per_rad_per_kg, 5.43, 1e-12);
  EXPECT_NEAR(ankle_impedance(0.228, p).damping_nms_per_rad_per_kg, 0.080, 1e-12);
  EXPECT_NEAR(ankle_impedance(0.80, p).stiffness_nm_per_rad_per_kg, p.swing_stiffness_nm_per_rad_per_kg, 1e-12);
}

TEST(AnkleImpedance, BoundedPeriodicAndContinuous) {
  const AnkleImpedanceParams p;
  double prev = ankle_impedance(0.0, p).stiffness_nm_per_rad_per_kg;
  for (int i = 1; i <= 2000; ++i) {
    const double ph = i / 1000.0;  // two strides
    const auto a = ankle_impedance(ph, p);
    EXPECT_GE(a.stiffness_nm_per_rad_per_kg, p.swing_stiffness_nm_per_rad_per_kg - 1e-12);
    EXPECT_LE(a.stiffness_nm_per_rad_per_kg, p.stance_stiffness_nm_per_rad_per_kg + 1e-12);
    EXPECT_GE(a.damping_nms_per_rad_per_kg, 0.016 - 1e-12);
    EXPECT_LE(a.damping_nms_per_rad_per_kg, 0.080 + 1e-12);
    EXPECT_LT(std::abs(a.stiffness_nm_per_rad_per_kg - prev), 0.05) << "jump at phase " << ph;
    prev = a.stiffness_nm_per_rad_per_kg;
    EXPECT_NEAR(a.stiffness_nm_per_rad_per_kg, ankle_impedance(ph - 1.0, p).stiffness_nm_per_rad_per_kg, 1e-9);
  }
}
