#include "talus/simrun/run_config.hpp"

#include <stdexcept>

#include "talus/config.hpp"

namespace talus::simrun {
namespace {

using config::ConfigNode;
using config::Range;

void read_layers(const ConfigNode& n, LayerOverrides& o) {
  auto layer = [&](const char* key, int& field) {
    if (n.has(key)) field = n.required<bool>(key) ? 1 : 0;
  };
  layer("motor", o.motor);
  layer("screw", o.screw);
  layer("friction", o.friction);
  layer("end_stops", o.end_stops);
  layer("noise", o.noise);
  layer("quantization", o.quantization);
  layer("estimate_velocities", o.estimate_velocities);
  layer("wearer", o.wearer);
}

void read_world(const ConfigNode& root, WorldConfig& w) {
  if (root.has("plant")) {
    const std::string p = root.required_choice("plant", {"thesis", "realistic", "euler"});
    parse(p.c_str(), w.plant);
  }
  if (auto l = root.optional_child("layers")) read_layers(*l, w.layers);
  w.weight_kg = root.optional<double>("weight_kg", w.weight_kg, Range<double>{20.0, 200.0});
  w.seed = root.optional<unsigned long>("seed", w.seed);
  if (root.has("stride_s")) {
    w.strides = gait::StrideSchedule::constant(root.required<double>("stride_s", Range<double>{0.3, 3.0}));
  }
  if (root.has("strides_s"))
    w.strides = gait::StrideSchedule{root.required_list("strides_s", 1, 100000, {0.3, 3.0}), true};
  if (auto v = root.optional_child("stride_variation")) {
    const double mean = v->optional<double>("mean_s", 1.0, Range<double>{0.3, 3.0});
    const double cv = v->optional<double>("cv", 0.05, Range<double>{0.0, 0.5});
    const int count = v->optional<int>("count", 50, Range<int>{1, 100000});
    w.strides = gait::varying_strides(mean, cv, count, w.seed);
  }
  w.grf_scale = root.optional<double>("grf_scale", w.grf_scale, Range<double>{0.0, 10.0});
  w.swing_force_n = root.optional<double>("swing_force_n", w.swing_force_n, Range<double>{-1e4, 1e4});
  w.disturbance = root.optional<bool>("disturbance", w.disturbance);
  if (auto n = root.optional_child("wearer")) {
    w.wearer_stiffness_npm = n->optional<double>("stiffness_npm", w.wearer_stiffness_npm, Range<double>{0.0, 1e7});
    w.wearer_damping_nspm = n->optional<double>("damping_nspm", w.wearer_damping_nspm, Range<double>{0.0, 1e6});
  }
  w.arch_fsr_peak_n = root.optional<double>("arch_fsr_peak_n", w.arch_fsr_peak_n, Range<double>{0.5, 500.0});
  w.start_at_rest = root.optional<bool>("start_at_rest", w.start_at_rest);
}

void apply(const ConfigNode& root, RunConfig& c) {
  read_world(root, c.world);
  c.force_limit_n = root.optional<double>("force_limit_n", c.force_limit_n, Range<double>{0.0, 1e6});
  c.duration_s = root.optional<double>("duration_s", c.duration_s, Range<double>{0.0, 1e5});
  c.cycles = root.optional<int>("cycles", c.cycles, Range<int>{1, 100000});
  c.warmup_strides = root.optional<int>("warmup_strides", c.warmup_strides, Range<int>{0, 100000});
  c.actuator_delay_ticks = root.optional<int>("actuator_delay_ticks", c.actuator_delay_ticks, Range<int>{0, 100});
  c.csv_path = root.optional<std::string>("out", c.csv_path);
  c.csv_every = root.optional<int>("csv_every", c.csv_every, Range<int>{1, 1000000000});
  controller::read_law_sections(root, c.controller);
  if (c.controller.law == msg::LAW_SWITCHED_CABLE)
    root.fail("law", "talus-sim runs the series-elastic laws (adaptive | pid)");
  root.finish();
}

}  // namespace

void apply_run_file(const std::string& path, RunConfig& cfg) { apply(ConfigNode::load_file(path), cfg); }

void apply_run_text(const std::string& text, const std::string& name, RunConfig& cfg) {
  apply(ConfigNode::load_string(text, name), cfg);
}

void apply_controller_file(const std::string& path, RunConfig& cfg) {
  const ConfigNode root = ConfigNode::load_file(path);
  if (root.has("adaptive")) cfg.controller.adaptive = adaptive::AdaptiveLawParams{};
  controller::read_law_sections(root, cfg.controller);
  if (cfg.controller.law == msg::LAW_SWITCHED_CABLE) {
    root.fail("law", "talus-sim runs the series-elastic laws (adaptive | pid); use --rig for switched-cable");
  }
  // Every key of the sections read is checked; the rest of the file is talus-controller's.
  for (const char* section : {"reference", "model", "actuator", "adaptive", "pid"}) {
    if (auto n = root.optional_child(section)) n->finish();
  }
}

int run_file_q(const std::string& path) {
  const ConfigNode root = ConfigNode::load_file(path);
  const auto ad = root.optional_child("adaptive");
  return ad && ad->has("q") ? ad->required<int>("q", Range<int>{1, 3}) : 0;
}

void apply_layer_override(const std::string& a, LayerOverrides& o) {
  const auto eq = a.find('=');
  if (eq == std::string::npos) throw std::runtime_error("layer override must be NAME=0|1, got '" + a + "'");
  const std::string name = a.substr(0, eq), val = a.substr(eq + 1);
  int v;
  if (val == "1" || val == "true" || val == "on") {
    v = 1;
  } else if (val == "0" || val == "false" || val == "off") {
    v = 0;
  } else {
    throw std::runtime_error("layer value must be 0|1, got '" + val + "'");
  }
  if (name == "motor") o.motor = v;
  else if (name == "screw") o.screw = v;
  else if (name == "friction") o.friction = v;
  else if (name == "end_stops") o.end_stops = v;
  else if (name == "noise") o.noise = v;
  else if (name == "quantization") o.quantization = v;
  else if (name == "estimate_velocities") o.estimate_velocities = v;
  else if (name == "wearer") o.wearer = v;
  else throw std::runtime_error("unknown layer '" + name + "'");
}

}  // namespace talus::simrun
