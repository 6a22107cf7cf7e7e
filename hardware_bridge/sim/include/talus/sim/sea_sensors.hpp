#pragma once
// Sensor chain of the thesis prototype, composed from the generic models in sensors.hpp:
//   motor encoder (1024 CT, x4) -> nut position x1 = angle * lead / (2*pi)      (§3.2)
//   50 mm linear potentiometer, 5 V, NI 9381 12-bit AI -> spring deflection   (§3.2, ch. 5)
//   heel position x2 = x1 + deflection                                        (§3.2)
//   FSR 402 under the arch, 10 kOhm divider, NI 9381 AI                       (ch. 5)
//   NI 9505 motor current feedback                                            (ch. 5)
//   velocities: encoder difference + mean filter; pot mean filter + difference (ch. 5)
// The arch load is a plain input (Newtons on the FSR), produced by the gait model.

#include <cstdint>

#include "talus/sim/sea_params.hpp"
#include "talus/sim/sea_plant.hpp"
#include "talus/sim/sensors.hpp"

namespace talus::sim {

struct SeaSensorFrame {
  double time_s = 0.0;
  // Raw values as the FPGA sees them.
  std::int64_t encoder_count = 0;
  std::uint32_t pot_code = 0;
  std::uint32_t fsr_code = 0;
  std::uint32_t current_code = 0;
  // SI values derived from the raw values (or from truth if quantization is off).
  double motor_angle_rad = 0.0;
  double transmission_position_m = 0.0;    // z_t
  double transmission_velocity_mps = 0.0;  // z_t'
  double pot_voltage_v = 0.0;
  double spring_deflection_m = 0.0;           // x2 - x1, compression +
  double spring_deflection_filtered_m = 0.0;  // ch. 5 mean filter (if estimating)
  double spring_deflection_rate_mps = 0.0;
  double heel_position_m = 0.0;    // z_h = z_t + deflection
  double heel_velocity_mps = 0.0;  // z_h' = z_t' + deflection'
  double motor_current_a = 0.0;
  double fsr_voltage_v = 0.0;
  double arch_load_estimate_n = 0.0;  // FSR curve inverted
};

class SeaSensors {
 public:
  // lead_m: ball-screw lead used to convert motor angle to nut position.
  SeaSensors(const SeaSensorParams& p, double lead_m);

  // Samples all channels from the plant truth. arch_load_n: force on the FSR [N] (>= 0).
  // dt_s: time since the previous sample (for the velocity estimators). Allocation-free.
  const SeaSensorFrame& sample(const SeaTruth& truth, double arch_load_n, double dt_s);

  void reset();  // clears filters and restarts the noise streams from params().seed
  const SeaSensorFrame& frame() const { return frame_; }
  const SeaSensorParams& params() const { return p_; }

 private:
  SeaSensorParams p_;
  double lead_m_;
  QuadratureEncoder encoder_;
  Adc pot_adc_;
  Fsr402 fsr_;
  Adc fsr_adc_;
  Adc current_adc_;
  VelocityEstimator v1_est_;
  VelocityEstimator defl_est_;
  SeaSensorFrame frame_;
};

}  // namespace talus::sim
