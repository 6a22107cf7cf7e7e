#pragma once
// config/controller.yaml, validated before anything starts: one parameter struct per law
// (talus_adaptive's AdaptiveLawParams, talus_laws' TwoLoopPidParams, ...), each loaded through its
// for_each_field visitor (talus/config_fields.hpp). talus-sim reads the same sections with the same
// code (read_law_sections) from its run files and from controller.yaml.
#include <string>
#include <vector>

#include "talus/adaptive/backstepping_law.hpp"
#include "talus/cable_law/params.hpp"
#include "talus/config.hpp"
#include "talus/contracts.hpp"
#include "talus/laws/force_to_current.hpp"
#include "talus/laws/gait_reference.hpp"
#include "talus/laws/reference_shaper.hpp"
#include "talus/laws/step_reference.hpp"
#include "talus/laws/stride_plan.hpp"
#include "talus/laws/two_loop_pid.hpp"
#include "talus/realtime.hpp"
#include "talus/system_config.hpp"

namespace talus::controller {

// Where the heel reference comes from (`reference.source`).
enum class ReferenceSource {
  Fsr,       // heel strike from the arch FSR + stride estimate (thesis Sec. 6.2): works on hardware
  SimTruth,  // simulated gait phase carried in SensorSample.truth: offline comparisons (Table 7.1)
  Step,      // a position step at reference.step (Table 7.2): bench tests
};
const char* to_string(ReferenceSource s);
bool parse(const char* s, ReferenceSource& out);

struct ReferenceConfig {
  ReferenceSource source = ReferenceSource::Fsr;
  laws::GaitReferenceParams gait{};    // fsr
  double arch_fsr_full_load_n = 40.0;  // fsr: FSR force counted as full arch load
  bool printed_derivatives = false;    // sim-truth: Appendix C's derivative formulas (docs/controllers.md)
  laws::StepReferenceParams step{};    // step
  // `reference.shaping`: the reference reshaped to what the actuator can follow, for either law
  // (reference_shaper.hpp). Its actuator envelope: bus voltage and terminal resistance from
  // `shaping.motor_file` (the plant file, preset `shaping.motor_preset`); torque constant, lead,
  // efficiency, current limit and moving mass from actuator: / model: (SeaDeviceLaw).
  laws::ReferenceShaperParams shaping{};
  std::string shaping_motor_file;  // relative to the file that names it
  std::string shaping_motor_preset = "realistic";
  // `reference.plan_file`: the subject's stride plan (stride_plan_file.hpp, relative to the file
  // that names it; empty = none). Its heel offset is added to the reference before either law
  // while the reference's stride period is within plan_period_tolerance of the plan's, faded in
  // and out over plan_fade_s; ControllerState reports the error against the reference without it.
  // Its heel force is the adaptive law's phase-model prior (adaptive_params()).
  std::string plan_file;
  double plan_period_tolerance = 0.1;  // relative
  double plan_fade_s = 0.5;
  double plan_settled_phase = 0.005;  // with calibrate_phase: applies once the learned phase moved less than this
  // The PID also feeds the plan's heel force forward (KnownHeelForce), as the adaptive law's prior.
  // Not the thesis's PID, which has no model of the load: off by default.
  bool plan_pid_heel_force = false;
  laws::StridePlan plan{};
  std::vector<double> plan_heel_force_mps2;  // [c0, a_1, b_1, ...] a_4 d along the plan
};

// The series-elastic model both laws are designed on (thesis eq. 4.1-4.2). On the realistic
// plant the transmission mass the laws see includes the motor/screw inertia reflected at the nut
// (docs/controllers.md, "Realistic plant at 1 kHz"): added to m1, but weightless.
struct LawModel {
  laws::SeaModel plant{};          // m1 (has weight), m2, k, g
  double reflected_mass_kg = 0.0;  // thesis: 0
  // The model the laws are designed on: m1 + the reflected mass.
  laws::SeaModel design() const;
  // The weight the reflected mass does not have: taken back out of the force command.
  double weightless_force_n() const { return reflected_mass_kg * plant.g_mps2; }
};

// Every law's current command, after the law (device_controller.hpp).
struct OutputLimits {
  double slew_a_per_s = 5000.0;  // |dI/dt| at most
  double arming_ramp_s = 0.1;    // after arming, |I| <= limit * t / ramp
  // Series-elastic: no current that winds the spring once it would coast past this deflection [m]
  // (spring_guard.hpp; 0 = off). Below safety.yaml's spring_sensor_range_m (the potentiometer's).
  double spring_guard_m = 0.020;
};

struct ControllerConfig {
  std::string file;
  DeviceConfig device;
  msg::ControlLaw law = msg::LAW_ADAPTIVE_BACKSTEPPING;
  bool follow_supervisor = true;  // false: TEST ONLY, run without an ARMED status
  double control_period_s = 1e-3;
  ReferenceConfig reference{};
  LawModel model{};
  laws::ForceToCurrentParams actuator{};
  OutputLimits output{};
  adaptive::AdaptiveLawParams adaptive{};  // plant and dt_s: from model and control_period_s (adaptive_params())
  laws::TwoLoopPidParams pid{};            // model: from model (pid_params())
  cable_law::SwitchedCableParams switched_cable{};
  RealtimeSettings realtime{};  // the answer thread: between the bridge (80) and the supervisor (70)
};

// The laws' parameters as the laws are built from them: with the design model and the period.
adaptive::AdaptiveLawParams adaptive_params(const ControllerConfig& c);
laws::TwoLoopPidParams pid_params(const ControllerConfig& c);
// The reference shaper with its actuator envelope: the motor file's bus voltage and resistance,
// torque constant, lead, efficiency and current limit from actuator:, the moving mass from model:.
laws::ReferenceShaperParams shaping_params(const ControllerConfig& c);

// The sections of the series-elastic laws in `root` onto `c`: law, control_period_s, reference,
// model, actuator, adaptive, pid. A key present overwrites, an absent one keeps c's value; every
// key is checked against its bounds, errors name file:line:key. Unknown keys are left to the
// caller's finish(). Shared by config/controller.yaml and talus-sim (run files, --controller-config).
void read_law_sections(const config::ConfigNode& root, ControllerConfig& c);

ControllerConfig load_controller_config(const std::string& file, const SystemConfig& sys,
                                        const std::string& device_override, const std::string& law_override);

msg::ControlLaw parse_law(const std::string& name);  // LAW_NONE if unknown
const char* law_name(msg::ControlLaw law);           // "adaptive", "pid", "switched-cable", "none"

}  // namespace talus::controller
