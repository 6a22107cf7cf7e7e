// The spring guard (controller/app/spring_guard.hpp): no current winds the series spring once it
// would coast past the guard; the side that eases it stays open; the window's slew holds.
#include <gtest/gtest.h>

#include <cmath>

#include "spring_guard.hpp"

using namespace talus::controller;

namespace {
const SpringGuardParams kGuard{0.020, 168.1, 26000.0};  // the shipped guard, nut and spring
const CurrentWindow kOpen{-5.0, 5.0};
}  // namespace

TEST(SpringGuard, CoastingDeflectionIsTheNutsEnergyInTheSpring) {
  // 1/2 k x_c^2 = 1/2 k x^2 + 1/2 M xdot^2
  const double x = 0.010, v = 0.2;
  EXPECT_NEAR(coasting_deflection_m(x, v, 168.1, 26000.0), std::sqrt(x * x + 168.1 / 26000.0 * v * v), 1e-15);
  EXPECT_NEAR(coasting_deflection_m(-x, -v, 168.1, 26000.0), std::sqrt(x * x + 168.1 / 26000.0 * v * v), 1e-15);
  EXPECT_EQ(coasting_deflection_m(x, -v, 168.1, 26000.0), x) << "easing: it winds no further";
  EXPECT_EQ(coasting_deflection_m(-x, v, 168.1, 26000.0), x);
}

TEST(SpringGuard, BelowTheGuardTheWindowIsUntouched) {
  bool limited = true;
  const auto w = spring_guard(kOpen, 0.015, 0.05, kGuard, limited);  // coasts to 15.5 mm
  EXPECT_FALSE(limited);
  EXPECT_EQ(w.lo_a, -5.0);
  EXPECT_EQ(w.hi_a, 5.0);
}

TEST(SpringGuard, AtTheGuardOnlyTheWindingSideCloses) {
  bool limited = false;
  // x > 0 (heel above the nut) growing: a negative current lowers the nut and winds it further.
  auto w = spring_guard(kOpen, 0.015, 0.15, kGuard, limited);  // coasts to 19.3 mm: still open
  EXPECT_FALSE(limited);
  w = spring_guard(kOpen, 0.016, 0.15, kGuard, limited);  // 20.1 mm
  EXPECT_TRUE(limited);
  EXPECT_EQ(w.lo_a, 0.0);
  EXPECT_EQ(w.hi_a, 5.0) << "the current that eases the spring stays allowed";
  // Mirrored.
  w = spring_guard(kOpen, -0.016, -0.15, kGuard, limited);
  EXPECT_TRUE(limited);
  EXPECT_EQ(w.lo_a, -5.0);
  EXPECT_EQ(w.hi_a, 0.0);
  // Past the guard but easing (the spring unwinds): nothing closes until the deflection itself is
  // at the guard.
  w = spring_guard(kOpen, 0.019, -0.3, kGuard, limited);
  EXPECT_FALSE(limited);
  w = spring_guard(kOpen, 0.021, -0.3, kGuard, limited);
  EXPECT_TRUE(limited);
  EXPECT_EQ(w.lo_a, 0.0);
}

TEST(SpringGuard, TheSlewLimitHolds) {
  // The previous answer was -4 A and the window's slew keeps this one in [-4.5, -3.5]: the guard
  // eases it as fast as allowed (to -3.5 A), it does not step to zero.
  bool limited = false;
  const auto w = spring_guard({-4.5, -3.5}, 0.022, 0.1, kGuard, limited);
  EXPECT_TRUE(limited);
  EXPECT_EQ(w.lo_a, -3.5);
  EXPECT_EQ(w.hi_a, -3.5);
}

TEST(SpringGuard, OffAtZeroAndNotFedNonFiniteReadings) {
  bool limited = true;
  auto w = spring_guard(kOpen, 0.024, 0.3, {0.0, 168.1, 26000.0}, limited);
  EXPECT_FALSE(limited);
  EXPECT_EQ(w.lo_a, -5.0);
  // A non-finite reading is the law's fault check's (it zeroes the output), not the guard's.
  w = spring_guard(kOpen, NAN, 0.3, kGuard, limited);
  EXPECT_FALSE(limited);
  EXPECT_EQ(w.hi_a, 5.0);
}
