#pragma once
// A recorded trial for replay tests: samples of the simulated series-elastic orthosis at
// 1 kHz, with some validity flags cleared and an e-stop episode, so nothing is uniform.
#include <fstream>
#include <string>
#include <vector>

#include "talus/bridge/replay_backend.hpp"
#include "talus/bridge/sim_sea_backend.hpp"

namespace talus::testing {

inline std::vector<msg::SensorSample> recorded_trial(std::size_t n) {
  bridge::SimSeaOptions o;
  o.world.sim = sim::sea_thesis_preset();
  bridge::SimSeaBackend sim(o);
  std::vector<msg::SensorSample> out;
  for (std::size_t i = 0; i < n; ++i) {
    msg::SensorSample s;
    sim.write(bridge::ActuatorFrame{0.5, true});
    sim.read(s);
    s.device_id(msg::DEVICE_LEFT);
    s.sequence_number(1000 + i);  // as recorded: the bridge that recorded it numbered them
    s.publish_time_ns(1'700'000'000'000'000'000 + static_cast<int64_t>(i) * 1'000'123);
    if (i % 7 == 3) s.valid().spring(false);
    if (i % 11 == 5) s.valid().arch_fsr(false);
    s.hw_estop_active(i >= n / 2 && i < n / 2 + 20);
    s.counters().frames_missing(static_cast<uint32_t>(i / 50));
    out.push_back(s);
  }
  return out;
}

inline void write_csv(const std::string& path, const std::vector<msg::SensorSample>& samples) {
  std::ofstream f(path);
  f << "# test trial\n";
  trialfile::write_csv(f, samples);
}

// True if `got` carries what `want` recorded: measurement, raw, validity, e-stop, hardware
// time (shifted by `time_offset_ns`), truth. (Ids, sequence, publish time, applied output and
// counters are the replaying bridge's own.)
inline bool same_recorded_fields(const msg::SensorSample& want, const msg::SensorSample& got,
                                 int64_t time_offset_ns = 0) {
  return got.device_kind() == want.device_kind() && got.hw_time_ns() == want.hw_time_ns() + time_offset_ns &&
         got.transmission_position_m() == want.transmission_position_m() &&
         got.transmission_velocity_mps() == want.transmission_velocity_mps() &&
         got.heel_position_m() == want.heel_position_m() && got.heel_velocity_mps() == want.heel_velocity_mps() &&
         got.spring_deflection_m() == want.spring_deflection_m() && got.motor_current_a() == want.motor_current_a() &&
         got.arch_fsr_v() == want.arch_fsr_v() && got.ankle_angle_rad() == want.ankle_angle_rad() &&
         got.ankle_velocity_radps() == want.ankle_velocity_radps() && got.motor_angle_rad() == want.motor_angle_rad() &&
         got.motor_velocity_radps() == want.motor_velocity_radps() && got.cable_tension_n() == want.cable_tension_n() &&
         got.heel_fsr_v() == want.heel_fsr_v() && got.toe_fsr_v() == want.toe_fsr_v() && got.raw() == want.raw() &&
         got.hw_estop_active() == want.hw_estop_active() && got.valid() == want.valid() && got.truth() == want.truth();
}

}  // namespace talus::testing
