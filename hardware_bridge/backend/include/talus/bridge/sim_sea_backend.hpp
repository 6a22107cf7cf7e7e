#pragma once
// sim-sea: the thesis's series-elastic orthosis simulated (talus::world::SeaWorld) behind the
// backend interface. The default backend of the product.
#include <string>

#include "talus/bridge/backend.hpp"
#include "talus/world/sea_world.hpp"

namespace talus::bridge {

struct SimSeaOptions {
  world::SeaWorldParams world{};
  double period_s = 1e-3;  // bridge tick
  std::string estop_file;  // simulated hardware e-stop: active while this file exists
};

// The sample of the simulated orthosis: sensor frame `f` (from w.sample()) as measurement, raw
// counts and validity, the world's truth and gait phase as SimulationTruth, hw_time from the
// plant's clock. Everything a backend fills but the e-stop input.
void fill_sample(const world::SeaWorld& w, const sim::SeaSensorFrame& f, msg::SensorSample& s);

class SimSeaBackend : public Backend {
 public:
  explicit SimSeaBackend(const SimSeaOptions& o);
  std::string name() const override { return "sim-sea"; }
  msg::DeviceKind device_kind() const override { return msg::DEVICE_KIND_SERIES_ELASTIC; }
  bool read(msg::SensorSample& out) override;
  void write(const ActuatorFrame& f) override { held_ = f; }
  const world::SeaWorld& world() const { return world_; }

  // Actuator force the plant's force input receives for current `i` (ideal drive and screw,
  // thesis eq. 3.1: F = 2*pi*eta*kt*i / p). Used only by force-input (thesis) presets.
  double force_for_current(double current_a) const;

 private:
  SimSeaOptions o_;
  world::SeaWorld world_;
  ActuatorFrame held_{};
  bool first_ = true;
};

}  // namespace talus::bridge
