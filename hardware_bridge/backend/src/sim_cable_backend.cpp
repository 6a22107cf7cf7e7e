#include "talus/bridge/sim_cable_backend.hpp"

#include <sys/stat.h>

namespace talus::bridge {

SimCableBackend::SimCableBackend(const SimCableOptions& o) : o_(o), rig_(o.plant, o.gait, o.seed) {}

bool SimCableBackend::read(msg::SensorSample& s) {
  const cable_plant::CableMeasurement& m =
      first_ ? rig_.plant().measurement() : rig_.step(cable_plant::CableCommand{held_.enable ? held_.current_a : 0.0});
  first_ = false;
  const auto& t = rig_.plant().truth();

  s.device_kind(msg::DEVICE_KIND_CABLE);
  s.hw_time_ns(m.hw_time_ns);
  s.ankle_angle_rad(m.ankle_angle_rad);
  s.ankle_velocity_radps(m.ankle_velocity_radps);
  s.motor_angle_rad(m.motor_angle_rad);
  s.motor_velocity_radps(m.motor_velocity_radps);
  s.cable_tension_n(m.cable_tension_n);
  s.heel_fsr_v(m.heel_fsr_v);
  s.toe_fsr_v(m.toe_fsr_v);
  s.motor_current_a(m.motor_current_a);

  auto& r = s.raw();
  r.ankle_encoder_counts(m.ankle_encoder_counts);
  r.motor_encoder_counts(m.motor_encoder_counts);
  r.load_cell_adc(m.load_cell_adc);
  r.heel_fsr_adc(m.heel_fsr_adc);
  r.toe_fsr_adc(m.toe_fsr_adc);
  r.motor_current_adc(m.motor_current_adc);

  auto& v = s.valid();
  v.ankle(true);
  v.motor_angle(true);
  v.cable_tension(true);
  v.heel_fsr(true);
  v.toe_fsr(true);
  v.motor_current(true);

  struct stat st;
  s.hw_estop_active(!o_.estop_file.empty() && ::stat(o_.estop_file.c_str(), &st) == 0);

  auto& tr = s.truth();
  tr.present(true);
  tr.ankle_angle_rad(t.ankle_angle_rad);
  tr.cable_tension_n(t.cable_tension_n);
  tr.disturbance_n(t.human_torque_nm + t.disturbance_nm);  // torque on the ankle besides the cable [N m]
  tr.gait_phase(t.gait_phase);
  tr.stride_period_s(t.stride_period_s);
  return true;
}

}  // namespace talus::bridge
