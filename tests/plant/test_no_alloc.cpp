// step() and sample() must not allocate: count operator new (tests/support/alloc_counter.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "alloc_counter.hpp"
#include "talus/sim/sea_plant.hpp"
#include "talus/sim/sea_sensors.hpp"
#include "talus/sim/sensors.hpp"

using namespace talus::sim;

TEST(NoAlloc, CounterSeesAllocations) {
  talus::test::CountingAllocations c;
  void* p = ::operator new(16);  // a direct call cannot be elided like a new-expression
  ::operator delete(p);
  EXPECT_EQ(c.news(), 1u);
}

TEST(NoAlloc, PlantStepAndSensorSampleDoNotAllocate) {
  const auto sim = sea_realistic_preset();
  SeaPlant plant(sim.plant);
  SeaSensors sensors(sim.sensors, sim.plant.screw.lead_m);
  MovingMean mean(32);
  Fsr402 fsr;
  talus::test::CountingAllocations c;
  double sink = 0.0;
  for (int k = 0; k < 200; ++k) {
    plant.step({10.0, 2.0, -30.0}, 1e-3);
    const auto& f = sensors.sample(plant.truth(), 20.0, 1e-3);
    sink += f.heel_position_m + mean.push(f.spring_deflection_m) + fsr.divider_voltage(3.0);
  }
  SeaPlant thesis_plant(sea_thesis_preset().plant);
  const uint64_t mid = c.news();
  for (int k = 0; k < 200; ++k) thesis_plant.step({9.81, 0.0, 0.0}, 1e-3);
  EXPECT_EQ(mid, 0u) << "the realistic plant, its sensors, building the thesis plant";
  EXPECT_EQ(c.news(), 0u) << "the thesis plant";
  EXPECT_TRUE(std::isfinite(sink));
}
