#include "controller_config.hpp"

#include <cstring>
#include <filesystem>

#include "stride_plan_file.hpp"

#include "talus/adaptive/params_fields.hpp"
#include "talus/cable_law/gain_conditions.hpp"
#include "talus/cable_law/params_fields.hpp"
#include "talus/config_fields.hpp"
#include "talus/laws/params_fields.hpp"

namespace talus::controller {

const char* to_string(ReferenceSource s) {
  switch (s) {
    case ReferenceSource::Fsr:
      return "fsr";
    case ReferenceSource::SimTruth:
      return "sim-truth";
    case ReferenceSource::Step:
      return "step";
  }
  return "?";
}

bool parse(const char* s, ReferenceSource& out) {
  for (const auto r : {ReferenceSource::Fsr, ReferenceSource::SimTruth, ReferenceSource::Step}) {
    if (std::strcmp(s, to_string(r)) == 0) return out = r, true;
  }
  return false;
}

laws::SeaModel LawModel::design() const {
  laws::SeaModel m = plant;
  m.m1_kg = plant.m1_kg + reflected_mass_kg;
  return m;
}

namespace {
using config::ConfigNode;
using config::Range;

// A visitor that hands every key on with `prefix` in front (a nested section).
template <class V>
struct Prefixed {
  const char* prefix;
  V& v;
  template <class F, class... B>
  void operator()(const char* key, F& field, const B&... bounds) const {
    v((std::string(prefix) + key).c_str(), field, bounds...);
  }
};

// `model:` (thesis eq. 4.1-4.2; units in the keys).
template <class V>
void for_each_field(LawModel& m, V&& v) {
  v("m1_kg", m.plant.m1_kg, 1e-3, 1e4);  // transmission mass: nut + coupling, has weight
  v("m2_kg", m.plant.m2_kg, 1e-3, 1e3);  // heel mass
  v("k_npm", m.plant.k_npm, 1.0, 1e8);   // series spring
  v("g_mps2", m.plant.g_mps2, 0.0, 100.0);
  v("reflected_mass_kg", m.reflected_mass_kg, 0.0, 1e4);  // added to m1 in the laws, weightless
}

// `reference:`: the source and, per source, its parameters.
template <class V>
void for_each_field(ReferenceConfig& r, V&& v) {
  v("source", r.source);  // fsr | sim-truth | step
  v("arch_fsr_full_load_n", r.arch_fsr_full_load_n, 0.5, 500.0);
  v("printed_derivatives", r.printed_derivatives);
  laws::for_each_field(r.gait, v);
  laws::for_each_field(r.step, Prefixed<V>{"step.", v});
  Prefixed<V> sh{"shaping.", v};
  sh("enabled", r.shaping.enabled);
  sh("motor_file", r.shaping_motor_file);  // the drive's bus voltage, the motor's resistance
  sh("motor_preset", r.shaping_motor_preset);
  sh("speed_margin", r.shaping.speed_margin, 0.05, 1.0);  // of the back-EMF speed limit
  sh("force_margin", r.shaping.force_margin, 0.05, 1.0);  // of the force limit, for accelerating the nut
  sh("bandwidth_radps", r.shaping.bandwidth_radps, 1.0, 2000.0);
  sh("smoothing_radps", r.shaping.smoothing_radps, 1.0, 2000.0);
  sh("preview_s", r.shaping.preview_s, -1.0, 0.5);                 // < 0: 2 / smoothing_radps
  v("plan_file", r.plan_file);                                     // the subject's stride plan ("" = none)
  v("plan_period_tolerance", r.plan_period_tolerance, 0.01, 0.5);  // |T - T_plan| / T_plan for the plan to apply
  v("plan_fade_s", r.plan_fade_s, 0.01, 5.0);                      // the plan faded in and out over this
  v("plan_settled_phase", r.plan_settled_phase, 1e-4, 0.15);       // learned phase's last step for the plan to apply
  v("plan_pid_heel_force", r.plan_pid_heel_force);                 // the PID feeds the plan's heel force forward
}

// reference.plan_file: the stride plan, relative to the file that names it.
void read_plan_file(const ConfigNode& ref, ReferenceConfig& r) {
  namespace fs = std::filesystem;
  fs::path p(r.plan_file);
  if (p.is_relative()) p = fs::path(ref.file()).parent_path() / p;
  if (!fs::exists(p))
    ref.fail("plan_file", "file '" + p.string() + "' does not exist (talus sim --write-plan makes one)");
  const StridePlanFile f = load_stride_plan(p.string());
  r.plan = f.heel;
  r.plan_heel_force_mps2 = f.heel_force_mps2;
}

// reference.shaping.motor_file: the motor and drive numbers of the envelope, from the plant file
// (one source: the datasheet values there), relative to the file that names it.
void read_shaping_motor(const ConfigNode& ref, ReferenceConfig& r) {
  namespace fs = std::filesystem;
  const ConfigNode sh = ref.child("shaping");
  if (r.shaping_motor_file.empty())
    sh.fail("motor_file", "needed when shaping is enabled (the plant file with the drive's bus voltage)");
  fs::path p(r.shaping_motor_file);
  if (p.is_relative()) p = fs::path(ref.file()).parent_path() / p;
  if (!fs::exists(p)) sh.fail("motor_file", "file '" + p.string() + "' does not exist");
  const ConfigNode plant = ConfigNode::load_file(p.string());
  if (!plant.has(r.shaping_motor_preset))
    sh.fail("motor_preset", "no preset '" + r.shaping_motor_preset + "' in " + p.string());
  const ConfigNode pl = plant.child(r.shaping_motor_preset).child("plant");
  r.shaping.actuator.bus_voltage_v = pl.child("drive").required<double>("bus_voltage_v", Range<double>{1.0, 1000.0});
  r.shaping.actuator.terminal_resistance_ohm =
      pl.child("motor").required<double>("terminal_resistance_ohm", Range<double>{1e-4, 100.0});
}

// `output:`: the current command after the law (device_controller.hpp).
template <class V>
void for_each_field(OutputLimits& o, V&& v) {
  v("slew_a_per_s", o.slew_a_per_s, 1.0, 1e7);       // |dI/dt| at most [A/s]
  v("arming_ramp_s", o.arming_ramp_s, 0.0, 10.0);    // after arming |I| <= limit * t / ramp [s]
  v("spring_guard_m", o.spring_guard_m, 0.0, 0.05);  // no current winds the spring past this [m]
}

template <class P, class ForEach>
void read_section(const ConfigNode& root, const char* key, P& params, ForEach&& for_each) {
  if (auto n = root.optional_child(key)) config::load_fields(*n, params, for_each);
}

}  // namespace

adaptive::AdaptiveLawParams adaptive_params(const ControllerConfig& c) {
  adaptive::AdaptiveLawParams p = c.adaptive;
  const laws::SeaModel m = c.model.design();
  p.plant.m1_kg = m.m1_kg;
  p.plant.m2_kg = m.m2_kg;
  p.plant.k_npm = m.k_npm;
  p.plant.g_mps2 = m.g_mps2;
  p.dt_s = c.control_period_s;
  // The stride plan's heel force is where the phase model starts (and leaks back to), unless the
  // configuration gives a prior itself: its first 2J + 1 coefficients, zero beyond the plan's.
  const int J = p.phase_model.harmonics;
  if (J > 0 && p.phase_model.psi0.empty() && c.reference.plan.enabled && !c.reference.plan_heel_force_mps2.empty()) {
    p.phase_model.psi0.assign(2 * static_cast<std::size_t>(J) + 1, 0.0);
    for (std::size_t i = 0; i < p.phase_model.psi0.size() && i < c.reference.plan_heel_force_mps2.size(); ++i)
      p.phase_model.psi0[i] = c.reference.plan_heel_force_mps2[i];
  }
  return p;
}

laws::TwoLoopPidParams pid_params(const ControllerConfig& c) {
  laws::TwoLoopPidParams p = c.pid;
  p.model = c.model.design();
  return p;
}

laws::ReferenceShaperParams shaping_params(const ControllerConfig& c) {
  laws::ReferenceShaperParams p = c.reference.shaping;
  auto& a = p.actuator;
  a.torque_constant_nm_per_a = c.actuator.torque_constant_nm_per_a;
  a.lead_m = c.actuator.lead_m;
  a.efficiency = c.actuator.efficiency;
  a.current_limit_a = c.actuator.current_limit_a;
  a.moving_mass_kg = c.model.design().m1_kg;
  return p;
}

msg::ControlLaw parse_law(const std::string& name) {
  if (name == "adaptive") return msg::LAW_ADAPTIVE_BACKSTEPPING;
  if (name == "pid") return msg::LAW_PID;
  if (name == "switched-cable") return msg::LAW_SWITCHED_CABLE;
  return msg::LAW_NONE;
}

const char* law_name(msg::ControlLaw law) {
  switch (law) {
    case msg::LAW_ADAPTIVE_BACKSTEPPING:
      return "adaptive";
    case msg::LAW_PID:
      return "pid";
    case msg::LAW_SWITCHED_CABLE:
      return "switched-cable";
    default:
      return "none";
  }
}

void read_law_sections(const ConfigNode& root, ControllerConfig& c) {
  if (root.has("law")) c.law = parse_law(root.required_choice("law", {"adaptive", "pid", "switched-cable"}));
  c.control_period_s = root.optional<double>("control_period_s", c.control_period_s, Range<double>{1e-5, 0.1});
  read_section(root, "reference", c.reference, [](auto& p, auto&& v) { for_each_field(p, v); });
  read_section(root, "model", c.model, [](auto& p, auto&& v) { for_each_field(p, v); });
  read_section(root, "actuator", c.actuator, [](auto& p, auto&& v) { laws::for_each_field(p, v); });
  read_section(root, "adaptive", c.adaptive, [](auto& p, auto&& v) { adaptive::for_each_field(p, v); });
  read_section(root, "pid", c.pid, [](auto& p, auto&& v) { laws::for_each_field(p, v); });
  // What one key's bounds cannot say.
  if (auto ref = root.optional_child("reference")) {
    // Read whenever named, so that turning shaping on (a run file, a test) finds the envelope.
    if (ref->optional_child("shaping") && (c.reference.shaping.enabled || !c.reference.shaping_motor_file.empty())) {
      read_shaping_motor(*ref, c.reference);
    }
    if (ref->has("plan_file")) {
      c.reference.plan = {};
      c.reference.plan_heel_force_mps2.clear();
      if (!c.reference.plan_file.empty()) read_plan_file(*ref, c.reference);
    }
    if (c.reference.plan.enabled && c.reference.shaping.enabled)
      ref->fail(ref->has("plan_file") ? "plan_file" : "shaping",
                "a stride plan and reference.shaping both reshape the reference: use one (plan_file: \"\" or "
                "shaping.enabled: false)");
    if (c.reference.plan_pid_heel_force && !c.reference.plan.enabled)
      ref->fail("plan_pid_heel_force", "needs a stride plan (reference.plan_file) whose heel force it feeds forward");
    const auto& s = c.reference.gait.strike;
    if (s.off_threshold >= s.on_threshold) ref->fail("strike_off_load", "must be below strike_on_load (hysteresis)");
    const auto& g = c.reference.gait;
    if (g.calibration.enabled) {
      if (g.calibration.min_phase > g.calibration.max_phase)
        ref->fail("calibration_min_phase", "must not be above calibration_max_phase");
      if (g.phase_at_detection < g.calibration.min_phase || g.phase_at_detection > g.calibration.max_phase)
        ref->fail("phase_at_detection",
                  "is where the learned phase starts: it must lie in [calibration_min_phase, "
                  "calibration_max_phase] when calibrate_phase is on");
    }
  }
  if (auto ad = root.optional_child("adaptive")) {
    const auto& o = c.adaptive.observer;
    const std::size_t n = 2 * static_cast<std::size_t>(o.q) + 1;
    if (!o.poles_radps.empty() && o.poles_radps.size() != n) {
      ad->fail("observer_poles_radps", "needs 2q+1 = " + std::to_string(n) + " values for q = " + std::to_string(o.q) +
                                           ", got " + std::to_string(o.poles_radps.size()));
    }
  }
}

ControllerConfig load_controller_config(const std::string& file, const SystemConfig& sys,
                                        const std::string& device_override, const std::string& law_override) {
  const ConfigNode root = ConfigNode::load_file(file);
  ControllerConfig c;
  c.file = file;
  c.device = resolve_device(root, sys, device_override);
  // The product names its law, period and every law section; talus-sim's run files need not.
  root.required_choice("law", {"adaptive", "pid", "switched-cable"});
  root.required<double>("control_period_s");
  for (const char* section : {"reference", "model", "actuator", "adaptive", "pid"}) root.child(section);
  // `law:` is the series-elastic device's law, `cable_law:` the cable device's: one controller.yaml
  // serves every rig (the device's kind in talus.yaml or the rig picks), a mixed bilateral one too.
  const msg::ControlLaw cable_law = parse_law(root.optional_choice("cable_law", "switched-cable", {"switched-cable"}));
  read_law_sections(root, c);
  if (c.device.kind == msg::DEVICE_KIND_CABLE && c.law != msg::LAW_SWITCHED_CABLE) c.law = cable_law;
  if (!law_override.empty()) c.law = parse_law(law_override);
  c.follow_supervisor = root.optional<bool>("follow_supervisor", true);
  c.realtime = read_realtime(root.optional_child("realtime"), 75);
  // `output:` (DeviceController: slew and arming ramp of every law's current) is the process's,
  // not a law section: talus-sim's single runs drive the law's current as it is.
  if (auto o = root.optional_child("output")) {
    config::load_fields(
        *o, c.output, [](auto& p, auto&& v) { for_each_field(p, v); }, /*require_all=*/true);
  }
  if (auto sc = root.optional_child("switched_cable")) {
    namespace fs = std::filesystem;
    fs::path p(sc->required<std::string>("params_file"));
    if (p.is_relative()) p = fs::path(file).parent_path() / p;
    if (!fs::exists(p)) sc->fail("params_file", "file '" + p.string() + "' does not exist");
    const ConfigNode params = ConfigNode::load_file(p.string());
    config::load_fields(params, c.switched_cable, [](auto& x, auto&& v) { cable_law::for_each_field(x, v); });
    params.finish();
    if (c.law == msg::LAW_SWITCHED_CABLE) {
      // IFAC 2024 Theorems 1-2: refuse to start with gains the stability argument does not cover.
      const auto check = cable_law::check_gain_conditions(c.switched_cable);
      if (!check.ok) throw config::ConfigError(p.string() + ": gain conditions violated: " + check.message);
    }
  }
  root.finish();
  if (c.device.kind == msg::DEVICE_KIND_CABLE && c.law != msg::LAW_SWITCHED_CABLE) {
    throw config::ConfigError(file + ": law '" + law_name(c.law) + "' is for the series-elastic device; device '" +
                              c.device.name + "' is a cable device (use switched-cable)");
  }
  if (c.device.kind != msg::DEVICE_KIND_CABLE && c.law == msg::LAW_SWITCHED_CABLE) {
    throw config::ConfigError(file + ": law 'switched-cable' drives a cable device; device '" + c.device.name +
                              "' is series_elastic in talus.yaml");
  }
  return c;
}

}  // namespace talus::controller
