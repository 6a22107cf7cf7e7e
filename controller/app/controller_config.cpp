#include "controller_config.hpp"

#include <cmath>
#include <filesystem>

#include "talus/cable_law/gain_conditions.hpp"
#include "talus/cable_law/params_fields.hpp"
#include "talus/config.hpp"
#include "talus/config_fields.hpp"

namespace talus::controller {
namespace {
using config::ConfigNode;
using config::Range;

void read_actuator(const ConfigNode& n, laws::ForceToCurrentParams& a) {
  a.lead_m = n.required<double>("lead_m", Range<double>{1e-4, 0.1});
  a.efficiency = n.required<double>("efficiency", Range<double>{0.1, 1.0});
  a.torque_constant_nm_per_a = n.required<double>("torque_constant_nm_per_a", Range<double>{1e-4, 10.0});
  a.current_limit_a = n.required<double>("current_limit_a", Range<double>{0.01, 100.0});
}

void read_adaptive(const ConfigNode& n, adaptive::AdaptiveLawParams& p, double dt) {
  p.dt_s = dt;
  p.observer.q = n.required<int>("q", Range<int>{1, adaptive::kMaxQ});
  if (n.has("observer_poles_radps")) {
    p.observer.poles_radps = n.required_list("observer_poles_radps", static_cast<std::size_t>(2 * p.observer.q + 1),
                                             static_cast<std::size_t>(2 * p.observer.q + 1), Range<double>{-1e6, -1e-6});
  }
  // eig(A+BK): either two real poles, or a damping ratio (and natural frequency, default
  // sqrt(k/m2)) for the heel-on-spring mode (docs/controllers.md, "Realistic plant at 1 kHz").
  p.gains.x_damping_ratio = n.optional<double>("x_damping_ratio", 0.0, Range<double>{0.0, 100.0});
  p.gains.x_natural_frequency_radps =
      n.optional<double>("x_natural_frequency_radps", 0.0, Range<double>{0.0, 1e6});
  if (p.gains.x_damping_ratio <= 0.0 || n.has("x_poles_radps")) {
    const auto poles = n.required_list("x_poles_radps", 2, 2, Range<double>{-1e6, -1e-6});
    p.gains.x_poles_radps = {poles[0], poles[1]};
  }
  p.gains.lyapunov_q = n.optional<double>("lyapunov_q", p.gains.lyapunov_q, Range<double>{1e-9, 1e9});
  p.gains.ke2 = n.required<double>("ke2", Range<double>{0.0, 1e9});
  p.gains.ke3 = n.required<double>("ke3", Range<double>{0.0, 1e9});
  p.gains.gamma = n.required<double>("gamma", Range<double>{0.0, 1e6});
  p.gains.rho2 = n.optional<double>("rho2", p.gains.rho2, Range<double>{0.0, 1e6});
  p.gains.rho3 = n.optional<double>("rho3", p.gains.rho3, Range<double>{0.0, 1e6});
  p.blend_time_s = n.optional<double>("blend_time_s", p.blend_time_s, Range<double>{0.0, 10.0});
  // theta_hat(0) for the stride harmonics 2 pi k / T: d_hat works from the first tick (a disturbance
  // observer) instead of waiting for the adaptation (docs/controllers.md, "Realistic plant at 1 kHz").
  const double prior_T = n.optional<double>("theta_prior_period_s", 0.0, Range<double>{0.0, 10.0});
  if (prior_T > 0.0) {
    for (int k = 1; k <= p.observer.q; ++k) p.theta_prior_omegas_radps.push_back(2.0 * M_PI * k / prior_T);
  }
  p.force_fault_n = n.optional<double>("force_fault_n", p.force_fault_n, Range<double>{1.0, 1e7});
}

void read_pid(const ConfigNode& n, laws::TwoLoopPidParams& p) {
  p.outer_damping_ratio = n.optional<double>("outer_damping_ratio", 0.0, Range<double>{0.0, 100.0});
  p.outer_natural_frequency_radps = n.optional<double>("outer_natural_frequency_radps", 0.0, Range<double>{0.0, 1e6});
  if (p.outer_damping_ratio <= 0.0 || n.has("outer_poles_radps")) {
    const auto outer = n.required_list("outer_poles_radps", 2, 2, Range<double>{-1e6, -1e-6});
    p.outer_pole1_radps = outer[0];
    p.outer_pole2_radps = outer[1];
  }
  const auto inner = n.required_list("inner_poles_radps", 2, 2, Range<double>{-1e6, -1e-6});
  p.inner_pole1_radps = inner[0];
  p.inner_pole2_radps = inner[1];
  p.k_i_outer = n.required<double>("k_i_outer", Range<double>{0.0, 1e9});
  p.k_i_inner = n.required<double>("k_i_inner", Range<double>{0.0, 1e9});
  // appendix_c: the printed prefactor a1/a3 (= 1/(m1 a3)), right only for the thesis' m1 = 0.5 kg
  // reproduction; consistent: m1/a3, needed as soon as m1 is the real (reflected) transmission mass.
  p.form = n.optional_choice("form", "appendix_c", {"appendix_c", "consistent"}) == "consistent"
               ? laws::PidForm::kConsistent
               : laws::PidForm::kAppendixC;
  p.integral = n.optional_choice("integral", "appendix_c", {"appendix_c", "integrator"}) == "integrator"
                   ? laws::IntegralSource::kIntegrator
                   : laws::IntegralSource::kAppendixC;
  p.ki_extra_outer = n.optional<double>("ki_extra_outer", 0.0, Range<double>{0.0, 1e9});
  p.ki_extra_inner = n.optional<double>("ki_extra_inner", 0.0, Range<double>{0.0, 1e9});
}

}  // namespace

msg::ControlLaw parse_law(const std::string& name) {
  if (name == "adaptive") return msg::LAW_ADAPTIVE_BACKSTEPPING;
  if (name == "pid") return msg::LAW_PID;
  if (name == "switched-cable") return msg::LAW_SWITCHED_CABLE;
  return msg::LAW_NONE;
}

const char* law_name(msg::ControlLaw law) {
  switch (law) {
    case msg::LAW_ADAPTIVE_BACKSTEPPING: return "adaptive";
    case msg::LAW_PID: return "pid";
    case msg::LAW_SWITCHED_CABLE: return "switched-cable";
    default: return "none";
  }
}

ControllerConfig load_controller_config(const std::string& file, const SystemConfig& sys, const std::string& device_override,
                                        const std::string& law_override) {
  const ConfigNode root = ConfigNode::load_file(file);
  ControllerConfig c;
  c.file = file;
  c.device = resolve_device(root, sys, device_override);
  const std::string law = root.required_choice("law", {"adaptive", "pid", "switched-cable"});
  c.law = parse_law(law_override.empty() ? law : law_override);
  c.follow_supervisor = root.optional<bool>("follow_supervisor", true);
  c.control_period_s = root.required<double>("control_period_s", Range<double>{1e-5, 0.1});

  const auto ref = root.child("reference");
  c.reference = ref.required_choice("source", {"fsr", "sim-truth"}) == "sim-truth" ? ReferenceSource::SimTruth
                                                                                     : ReferenceSource::Fsr;
  c.gait_reference.stride.initial_period_s = ref.optional<double>("initial_period_s", 1.0, Range<double>{0.3, 3.0});
  c.arch_fsr_full_load_n = ref.optional<double>("arch_fsr_full_load_n", 40.0, Range<double>{0.5, 500.0});
  c.gait_reference.strike.on_threshold = ref.optional<double>("strike_on_load", 0.30, Range<double>{0.01, 1.0});
  c.gait_reference.strike.off_threshold = ref.optional<double>("strike_off_load", 0.15, Range<double>{0.0, 1.0});
  if (c.gait_reference.strike.off_threshold >= c.gait_reference.strike.on_threshold) {
    ref.fail("strike_off_load", "must be below strike_on_load (hysteresis)");
  }

  // The model both laws are designed on (thesis eq. 4.1-4.2). On the realistic plant the
  // transmission mass the law sees includes the motor/screw inertia reflected at the nut.
  const auto model = root.child("model");
  const double m1 = model.required<double>("m1_kg", Range<double>{1e-3, 1e4});
  const double m2 = model.required<double>("m2_kg", Range<double>{1e-3, 1e3});
  const double k = model.required<double>("k_npm", Range<double>{1.0, 1e8});
  // Motor + screw + coupling inertia reflected to the nut (weightless): the laws add it to m1, the
  // actuator stage removes its weight again (device_law.cpp), as talus-sim's law_reflected_mass_kg.
  c.law_reflected_mass_kg = model.optional<double>("reflected_mass_kg", 0.0, Range<double>{0.0, 1e4});
  c.adaptive.plant.m1_kg = c.pid.model.m1_kg = m1 + c.law_reflected_mass_kg;
  c.adaptive.plant.m2_kg = c.pid.model.m2_kg = m2;
  c.adaptive.plant.k_npm = c.pid.model.k_npm = k;
  read_actuator(root.child("actuator"), c.actuator);
  if (auto o = root.optional_child("output")) {
    c.output.slew_a_per_s = o->required<double>("slew_a_per_s", Range<double>{1.0, 1e7});
    c.output.arming_ramp_s = o->required<double>("arming_ramp_s", Range<double>{0.0, 10.0});
  }
  const auto ad = root.child("adaptive");
  read_adaptive(ad, c.adaptive, c.control_period_s);
  read_pid(root.child("pid"), c.pid);
  if (auto sc = root.optional_child("switched_cable")) {
    namespace fs = std::filesystem;
    fs::path p(sc->required<std::string>("params_file"));
    if (p.is_relative()) p = fs::path(file).parent_path() / p;
    if (!fs::exists(p)) sc->fail("params_file", "file '" + p.string() + "' does not exist");
    const ConfigNode params = ConfigNode::load_file(p.string());
    config::load_fields(params, c.switched_cable, [](auto& x, auto&& v) { cable_law::forEachField(x, v); });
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
