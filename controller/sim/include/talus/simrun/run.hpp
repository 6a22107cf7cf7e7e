#pragma once
// One closed-loop run of talus-sim, composed as the rig is: the simulated orthosis on a subject
// (talus_world: gait clock, disturbance, SeaPlant, sensors) gives a SensorSample each control
// period, talus-controller's law (talus_controller_core: make_device_law from a ControllerConfig)
// answers it, and its force (force-input plants) or current goes to the world over the next
// period. Single process, no DDS, deterministic for a given configuration and seed.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "controller_config.hpp"
#include "talus/gait/gait_clock.hpp"
#include "talus/world/sea_world.hpp"

namespace talus::simrun {

enum class PlantKind {
  kThesis,     // talus_plant, `thesis` preset (eq. 4.1-4.2, force input, ideal sensors, RK4)
  kRealistic,  // talus_plant, `realistic` preset (motor, current loop, back-EMF, screw, friction,
               // end stops, quantised noisy sensors), layers overridable
  kEuler,      // eq. 4.1-4.2 integrated exactly as Appendix C lines 213-229 (semi-implicit Euler
               // at the control step; talus_plant's AppendixCEuler), for cross-checking the thesis
};
const char* to_string(PlantKind);
bool parse(const char* s, PlantKind& out);

// Optional overrides of the preset's fidelity layers (-1 = preset value).
struct LayerOverrides {
  int motor = -1, screw = -1, friction = -1, end_stops = -1;
  int noise = -1, quantization = -1, estimate_velocities = -1;
  int wearer = -1;  // (f) the subject's ankle (sim.plant.layers.wearer)
};

// The simulated orthosis on a subject, as talus-sim sets up talus_world. The plant's masses and
// spring are the laws' model (controller.model.plant, thesis Sec. 6.1: the laws are designed on
// the plant), its drive's current limit the law's (controller.actuator).
struct WorldConfig {
  PlantKind plant = PlantKind::kThesis;
  LayerOverrides layers{};
  double weight_kg = 80.0;  // Table 6.1
  gait::StrideSchedule strides = gait::StrideSchedule::constant(1.0);
  double grf_scale = 1.0;             // Appendix C grfconst; 0 = no disturbance (step tests on a table)
  double swing_force_n = 10.0;        // Appendix C line 113
  bool disturbance = true;            // off on its own in step runs (Sec. 6.2: fixed to a table)
  double wearer_stiffness_npm = 0.0;  // a wearer (not in the thesis; docs/controllers.md "Realistic plant")
  double wearer_damping_nspm = 0.0;
  double arch_fsr_peak_n = 40.0;  // arch FSR force at full arch load (estimate, FSR 402 range 0.2-100 N)
  bool start_at_rest = false;     // false: all states 0 (Appendix C); true: hanging at rest on z_ref(0)
  std::uint64_t seed = 1;         // sensor noise
};

// The law of the thesis simulation (Sec. 6.1, Appendix C): PID, reference from the simulated
// gait phase, control period 1e-5 s, the thesis model without reflected mass, and the adaptive
// law's App. C gains and observer for q (adaptive::thesis_params).
controller::ControllerConfig thesis_controller(int q = 1);

struct RunConfig {
  WorldConfig world{};
  // The law, its period (= the simulation's control step), reference, model, actuator and gains:
  // what talus-controller runs (controller.yaml's sections), the thesis simulation's by default.
  controller::ControllerConfig controller = thesis_controller();
  double force_limit_n = 0.0;  // force-input plants: clip |F| (0 = none, the thesis simulation)
  // Timing.
  double duration_s = 0.0;  // 0 -> cycles * stride period sum
  int cycles = 3;           // Table 6.1: three gait cycles
  int warmup_strides = 0;   // excluded from rms_m / per-stride statistics at the start
  // Extra whole control periods between the command and the plant (0 = applied over the next
  // period, as the bridge does when the answer arrives in time; 1-2 = a late answer over DDS).
  int actuator_delay_ticks = 0;
  // Output.
  std::string csv_path;  // one row per control tick (every csv_every-th)
  int csv_every = 1;
  bool progress = false;  // progress on stderr
  std::string label;      // for progress messages
};

// The world talus-sim builds for `c` (the preset, its layers, the law model's masses, ...).
world::SeaWorldParams world_params(const RunConfig& c);

struct StrideStats {
  double start_s = 0.0, period_s = 0.0;
  double rms_m = 0.0, max_abs_m = 0.0;
};

struct RunResult {
  bool ok = true;  // no NaN, no law fault, |e| stayed below divergence_limit
  std::string failure;
  double duration_s = 0.0;
  std::int64_t ticks = 0;
  int cycles = 0;  // completed strides (clock) within the run
  // Table 7.1 metrics (see docs/controllers.md "Norms"):
  double norm2 = 0.0;             // ||e||_2 over all samples of the run / number of cycles  [m]
  double norm2_last_cycle = 0.0;  // ||e||_2 over the samples of the last full cycle          [m]
  double norminf_m = 0.0;         // max |e| over the run                                     [m]
  double rms_m = 0.0;             // RMS of e over strides >= warmup_strides                  [m]
  // With reference shaping (controller.yaml reference.shaping): e above is against the original
  // (target) reference; these over the same samples:
  double rms_tracked_m = 0.0;                    // RMS of z_h - the shaped reference the law tracked         [m]
  double rms_bound_m = 0.0;                      // RMS of shaped - target: what the nut cannot follow         [m]
  double saturated_fraction_after_warmup = 0.0;  // of ticks in strides >= warmup_strides
  // Where in the stride it saturated: share of those ticks saturated with the wearer's true gait phase in
  // tenth k (k = 0: from the heel strike to 10 % of the stride); the ten sum to the fraction above.
  std::array<double, 10> saturated_by_tenth{};
  // RMS of z_h - the healthy heel trajectory at the true gait phase (the wearer's own gait), same
  // samples: what the heel did for the wearer, whatever the reference's timing   [m]
  double rms_vs_gait_m = 0.0;
  double phase_at_detection = 0.0;  // the FSR reference's at the end (learned with calibrate_phase; NaN: none)
  double max_force_n = 0.0, rms_force_n = 0.0;  // the law's force F (eq. 4.21 / 4.26)
  double max_current_a = 0.0;
  double saturated_fraction = 0.0;  // of ticks
  // Envelope of the true plant state (supervisor limits, end stops; docs/controllers.md sec. 7).
  double heel_min_m = 0.0, heel_max_m = 0.0;                  // x2
  double transmission_min_m = 0.0, transmission_max_m = 0.0;  // x1
  double max_deflection_m = 0.0;                              // max |x2 - x1|
  double max_heel_speed_mps = 0.0;                            // max |v2|
  double max_motor_current_a = 0.0;                           // max |i| of the motor (realistic plant)
  std::int64_t heel_strikes_detected = 0;
  double final_period_estimate_s = 0.0;
  std::vector<StrideStats> strides;
  // Step mode (Table 7.2)
  double overshoot_pct = 0.0, settling_time_s = 0.0;
  bool settled = false;
  double wall_time_s = 0.0;
};

RunResult run(const RunConfig& cfg);

// Divergence guard: a run is declared unstable when |e| exceeds this.
inline constexpr double kDivergenceLimitM = 0.2;

}  // namespace talus::simrun
