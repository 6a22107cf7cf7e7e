#include "talus/sim/sea_sensors.hpp"

#include <algorithm>

namespace talus::sim {

namespace {
constexpr double kTwoPi = 6.283185307179586;
enum : std::uint64_t { kPotStream = 1, kFsrStream = 2, kCurrentStream = 3 };
}  // namespace

SeaSensors::SeaSensors(const SeaSensorParams& p, double lead_m)
    : p_(p),
      lead_m_(lead_m),
      encoder_(p.encoder),
      pot_adc_(p.pot_adc, derive_seed(p.seed, kPotStream)),
      fsr_(p.fsr),
      fsr_adc_(p.fsr_adc, derive_seed(p.seed, kFsrStream)),
      current_adc_(p.current_adc, derive_seed(p.seed, kCurrentStream)),
      v1_est_(p.transmission_velocity),
      defl_est_(p.deflection_velocity) {
  pot_adc_.set_noise_enabled(p.noise);
  fsr_adc_.set_noise_enabled(p.noise);
  current_adc_.set_noise_enabled(p.noise);
}

void SeaSensors::reset() {
  pot_adc_.reseed(derive_seed(p_.seed, kPotStream));
  fsr_adc_.reseed(derive_seed(p_.seed, kFsrStream));
  current_adc_.reseed(derive_seed(p_.seed, kCurrentStream));
  v1_est_.reset();
  defl_est_.reset();
  frame_ = SeaSensorFrame{};
}

const SeaSensorFrame& SeaSensors::sample(const SeaTruth& truth, double arch_load_n, double dt_s) {
  SeaSensorFrame& f = frame_;
  f.time_s = truth.time_s;

  // Encoder on the motor shaft: angle = 2*pi*x1/lead (rigid ball screw).
  f.encoder_count = encoder_.count(truth.motor_angle_rad);

  // Potentiometer across the spring: wiper = offset + deflection, 5 V across the track.
  const double pot_v = pot_adc_.add_noise_and_clip(
      p_.pot_supply_v * (p_.pot_zero_offset_m + truth.spring_deflection_m) / p_.pot_travel_m);
  f.pot_code = pot_adc_.quantize(pot_v);

  const double fsr_v = fsr_adc_.add_noise_and_clip(fsr_.divider_voltage(std::max(0.0, arch_load_n)));
  f.fsr_code = fsr_adc_.quantize(fsr_v);

  const double cur = current_adc_.add_noise_and_clip(truth.motor_current_a);
  f.current_code = current_adc_.quantize(cur);

  if (p_.quantization) {
    f.motor_angle_rad = encoder_.angle_from_count(f.encoder_count);
    f.pot_voltage_v = pot_adc_.code_to_volts(f.pot_code);
    f.fsr_voltage_v = fsr_adc_.code_to_volts(f.fsr_code);
    f.motor_current_a = current_adc_.code_to_volts(f.current_code);
  } else {
    f.motor_angle_rad = truth.motor_angle_rad;
    f.pot_voltage_v = pot_v;
    f.fsr_voltage_v = fsr_v;
    f.motor_current_a = cur;
  }
  if (p_.quantization || p_.noise) {
    f.transmission_position_m = f.motor_angle_rad * lead_m_ / kTwoPi;
    f.spring_deflection_m = f.pot_voltage_v / p_.pot_supply_v * p_.pot_travel_m - p_.pot_zero_offset_m;
    f.heel_position_m = f.transmission_position_m + f.spring_deflection_m;
  } else {  // ideal sensors report the truth itself, not its round trip through the conversions
    f.transmission_position_m = truth.x1_m;
    f.spring_deflection_m = truth.spring_deflection_m;
    f.heel_position_m = truth.x2_m;
  }
  f.arch_load_estimate_n = fsr_.force_from_voltage(f.fsr_voltage_v);

  if (p_.estimate_velocities) {
    f.transmission_velocity_mps = v1_est_.update(f.transmission_position_m, dt_s);
    f.spring_deflection_rate_mps = defl_est_.update(f.spring_deflection_m, dt_s);
    f.spring_deflection_filtered_m = defl_est_.filtered_position();
    f.heel_velocity_mps = f.transmission_velocity_mps + f.spring_deflection_rate_mps;
  } else {
    f.transmission_velocity_mps = truth.v1_mps;
    f.spring_deflection_rate_mps = truth.v2_mps - truth.v1_mps;
    f.spring_deflection_filtered_m = f.spring_deflection_m;
    f.heel_velocity_mps = truth.v2_mps;
  }
  return f;
}

}  // namespace talus::sim
