// The wearer layer of the simulated orthosis (talus_world with sim.plant.layers.wearer): on in the
// realistic preset, off in the thesis preset (Table 7.1 does not see it); the subject's ankle pulls
// the heel towards their trajectory with the literature impedance scaled by body mass; the ground
// reaction reaches the orthosis only while the heel is loaded (thesis §8).
#include <gtest/gtest.h>

#include <cmath>

#include "talus/gait/ankle_impedance.hpp"
#include "talus/gait/ankle_reference.hpp"
#include "talus/gait/disturbance.hpp"
#include "talus/gait/foot_load.hpp"
#include "talus/world/sea_world.hpp"

using namespace talus;

TEST(Wearer, OnInRealisticOffInThesis) {
  EXPECT_TRUE(sim::sea_realistic_preset().plant.layers.wearer);
  EXPECT_FALSE(sim::sea_thesis_preset().plant.layers.wearer);
}

TEST(Wearer, ImpedanceForceIsLiteratureStiffnessTimesWeightOverLeverSquared) {
  world::SeaWorldParams p;
  p.sim = sim::sea_thesis_preset();
  p.sim.plant.layers.wearer = true;
  p.disturbance_on = false;
  p.disturbance.weight_kg = 58.0;
  p.start_at_rest = true;
  p.rest_heel_m = 0.0;  // heel held 0; the subject's heel reference at phase 0 is z_u(0)
  world::SeaWorld w(p);
  const auto u = gait::heel_reference(0.0, 1.0);
  const auto a = gait::ankle_impedance(0.0);
  const double per = 58.0 / (0.086 * 0.086);
  const double expected =
      a.stiffness_nm_per_rad_per_kg * per * (u.z_m - 0.0) + a.damping_nms_per_rad_per_kg * per * u.dz_mps;
  EXPECT_NEAR(w.wearer_force_now_n(), expected, 1e-9 * std::abs(expected) + 1e-12);
  // Without the layer: no wearer force.
  p.sim.plant.layers.wearer = false;
  world::SeaWorld off(p);
  EXPECT_EQ(off.wearer_force_now_n(), 0.0);
}

TEST(Wearer, GroundReactionOnlyWhileTheHeelIsLoaded) {
  world::SeaWorldParams p;
  p.sim = sim::sea_thesis_preset();
  p.sim.plant.layers.wearer = true;
  p.disturbance.weight_kg = 68.0;
  p.wearer_stiffness_npm = 0.0;
  world::SeaWorld w(p);
  const double dt = 1e-3;
  double in_swing_max = 0.0, heel_max = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const double ph = w.gait().phase;
    const double ground = w.heel_load_now_n() - w.wearer_force_now_n();
    const double heel = gait::foot_loads(ph).heel;
    EXPECT_NEAR(ground, heel * gait::ground_disturbance_n(ph, p.disturbance), 1e-9) << "phase " << ph;
    if (heel == 0.0) in_swing_max = std::max(in_swing_max, std::abs(ground));
    else heel_max = std::max(heel_max, std::abs(ground));
    w.step(0.0, dt);
  }
  EXPECT_EQ(in_swing_max, 0.0);
  EXPECT_GT(heel_max, 100.0);
}

TEST(Wearer, SubjectAloneWalksTheHeelAlongTheirGait) {
  // No actuator force on a force-input plant with the nut free: the wearer's ankle moves the heel
  // (the 0.5 kg nut follows on the spring). The heel then tracks the healthy trajectory closely.
  world::SeaWorldParams p;
  p.sim = sim::sea_thesis_preset();
  p.sim.plant.layers.wearer = true;
  p.disturbance_on = false;
  p.disturbance.weight_kg = 58.0;
  p.strides = gait::StrideSchedule::constant(1.5);
  world::SeaWorld w(p);
  double se = 0.0;
  int n = 0;
  for (int i = 0; i < 6000; ++i) {
    // The nut's weight held by the actuator: F = (m1 + m2) g, the wearer moves the rest.
    w.step((p.sim.plant.transmission_mass_kg + p.sim.plant.heel_mass_kg) * p.sim.plant.gravity_mps2, 1e-3);
    if (i >= 3000) {
      const double e = w.truth().x2_m - gait::heel_reference(w.gait().phase, 1.5).z_m;
      se += e * e;
      ++n;
    }
  }
  EXPECT_LT(std::sqrt(se / n), 2e-3);
}
