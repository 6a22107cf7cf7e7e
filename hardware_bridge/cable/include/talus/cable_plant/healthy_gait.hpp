#pragma once
// The virtual human's healthy gait from talus_gait (thesis Appendix C ankle-angle fit, stride
// clock with varying stride periods, schematic heel/toe loads), and a convenience rig that drives
// the cable plant with it tick by tick.
#include <cstdint>

#include "talus/cable_plant/cable_plant.hpp"
#include "talus/gait/foot_load.hpp"
#include "talus/gait/gait_clock.hpp"

namespace talus::cable_plant {

struct HealthyGaitParams {
  double mean_stride_period_s = 1.1;  // self-selected treadmill walking, ~0.9 strides/s
  double stride_cv = 0.03;            // stride-to-stride variability (coefficient of variation)
  int stride_count = 64;              // length of the seeded schedule (then repeats)
  double start_phase = 0.0;           // 0 = heel strike
  gait::FootLoadParams foot_loads{};
};

// Healthy ankle trajectory of the current stride (angle + analytic time derivatives) and loads.
class HealthyGait {
 public:
  HealthyGait(const HealthyGaitParams& p, std::uint64_t seed);  // allocates the schedule
  void reset(std::uint64_t seed);                               // allocates (new schedule)
  void advance(double dt_s);                                    // allocation-free
  HealthyAnkleSample sample() const;
  const gait::GaitPhase& clock() const { return clock_.state(); }

 private:
  HealthyGaitParams p_;
  gait::GaitClock clock_;
};

// Plant + healthy gait advanced together: the usual closed-loop harness and bridge backend core.
class CableRig {
 public:
  CableRig(const CablePlantParams& plant, const HealthyGaitParams& gait, std::uint64_t seed);
  void reset(std::uint64_t seed);
  const CableMeasurement& step(const CableCommand& cmd);  // allocation-free
  const CablePlant& plant() const { return plant_; }
  CablePlant& plant() { return plant_; }
  const HealthyGait& gait() const { return gait_; }

 private:
  CablePlant plant_;
  HealthyGait gait_;
};

}  // namespace talus::cable_plant
