#include "talus/bridge/sim_sea_backend.hpp"

#include <sys/stat.h>

#include <cmath>

namespace talus::bridge {

SimSeaBackend::SimSeaBackend(const SimSeaOptions& o) : o_(o), world_(o.world) {}

double SimSeaBackend::force_for_current(double i) const {
  const auto& p = o_.world.sim.plant;
  return 2.0 * M_PI * p.screw.efficiency * p.motor.torque_constant_nm_per_a * i / p.screw.lead_m;
}

void fill_sample(const world::SeaWorld& w, const sim::SeaSensorFrame& f, msg::SensorSample& s) {
  const auto& t = w.truth();
  const auto& g = w.gait();
  s.device_kind(msg::DEVICE_KIND_SERIES_ELASTIC);
  s.hw_time_ns(static_cast<int64_t>(std::llround(t.time_s * 1e9)));
  s.transmission_position_m(f.transmission_position_m);
  s.transmission_velocity_mps(f.transmission_velocity_mps);
  s.heel_position_m(f.heel_position_m);
  s.heel_velocity_mps(f.heel_velocity_mps);
  s.spring_deflection_m(f.spring_deflection_m);
  s.motor_current_a(f.motor_current_a);
  s.arch_fsr_v(f.fsr_voltage_v);
  s.motor_angle_rad(f.motor_angle_rad);

  auto& r = s.raw();
  r.motor_encoder_counts(static_cast<int32_t>(f.encoder_count));
  r.spring_pot_adc(static_cast<uint16_t>(f.pot_code));
  r.arch_fsr_adc(static_cast<uint16_t>(f.fsr_code));
  r.motor_current_adc(static_cast<int16_t>(f.current_code));

  auto& v = s.valid();
  v.transmission(true);
  v.spring(true);
  v.motor_current(true);
  v.arch_fsr(true);
  v.motor_angle(true);

  auto& tr = s.truth();
  tr.present(true);
  tr.heel_position_m(t.x2_m);
  tr.heel_velocity_mps(t.v2_mps);
  tr.transmission_position_m(t.x1_m);
  tr.disturbance_n(w.disturbance_n());
  tr.gait_phase(g.phase);
  tr.stride_period_s(g.period_s);
}

bool SimSeaBackend::read(msg::SensorSample& s) {
  if (!first_) {
    const double i = held_.enable ? held_.current_a : 0.0;
    world_.step(world_.force_input() ? force_for_current(i) : i, o_.period_s);
  }
  fill_sample(world_, world_.sample(first_ ? 0.0 : o_.period_s), s);
  first_ = false;
  struct stat st;
  s.hw_estop_active(!o_.estop_file.empty() && ::stat(o_.estop_file.c_str(), &st) == 0);
  return true;
}

}  // namespace talus::bridge
