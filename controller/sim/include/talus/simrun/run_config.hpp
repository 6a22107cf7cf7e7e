#pragma once
// talus-sim's run files (config/sim/*.yaml) and talus-controller's controller.yaml onto a
// RunConfig, read through talus/config.hpp as every process reads its files: errors name
// file:line:column and the dotted key, unknown keys are errors (with a hint).
//
// A run file holds the world, the run and the law:
//   world:  plant (thesis | realistic | euler), layers {motor, screw, friction, end_stops, noise,
//           quantization, estimate_velocities}, weight_kg, stride_s | strides_s |
//           stride_variation {mean_s, cv, count}, grf_scale, swing_force_n, disturbance,
//           wearer {stiffness_npm, damping_nspm}, arch_fsr_peak_n, start_at_rest, seed
//   run:    force_limit_n, duration_s, cycles, warmup_strides, actuator_delay_ticks, out, csv_every
//   law:    the sections of controller.yaml, read by controller::read_law_sections: law,
//           control_period_s, reference {source, ...}, model, actuator, adaptive, pid
#include <string>

#include "talus/simrun/run.hpp"

namespace talus::simrun {

// The keys present overwrite `cfg`.
void apply_run_file(const std::string& path, RunConfig& cfg);
void apply_run_text(const std::string& text, const std::string& name, RunConfig& cfg);

// controller.yaml's law sections (law, control_period_s, reference, model, actuator, adaptive,
// pid) onto `cfg`, read by the code talus-controller reads them with; the process's own keys
// (device, follow_supervisor, switched_cable) are not read. With an adaptive section the
// adaptive law starts from the product's defaults (AdaptiveLawParams), not the thesis gains.
void apply_controller_file(const std::string& path, RunConfig& cfg);

// The adaptive.q a run file sets (0 if none): the thesis gains depend on it (thesis_controller).
int run_file_q(const std::string& path);

// "motor=1" etc. onto the overrides (--layer).
void apply_layer_override(const std::string& assignment, LayerOverrides& o);

}  // namespace talus::simrun
