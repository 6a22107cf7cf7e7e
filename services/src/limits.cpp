#include "talus/limits.hpp"

#include <cstdio>
#include <filesystem>
#include <optional>

#include "talus/config.hpp"

namespace talus::limits {
namespace {
namespace fs = std::filesystem;
using config::ConfigNode;

std::string amps(double a) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g A", a);
  return buf;
}

// "where = value" of one limit, for a message.
std::string text(const Limit& l) { return l.where + " = " + amps(l.value_a); }

// `node` at a dotted path of mappings, or nothing when a part is absent.
std::optional<ConfigNode> descend(const ConfigNode& root, const std::string& dotted) {
  ConfigNode n = root;
  std::size_t from = 0;
  while (from < dotted.size()) {
    const std::size_t dot = dotted.find('.', from);
    const std::string part = dotted.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
    auto c = n.optional_child(part);
    if (!c) return std::nullopt;
    n = *c;
    if (dot == std::string::npos) break;
    from = dot + 1;
  }
  return n;
}

// The number at `section.key` of `root` (section may be empty or dotted), with its place.
Limit read_limit(const ConfigNode& root, const std::string& section, const std::string& key) {
  auto n = section.empty() ? std::optional<ConfigNode>(root) : descend(root, section);
  if (!n || !n->has(key)) return {};
  return {n->required<double>(key), n->where(key)};
}

std::optional<ConfigNode> load_if_present(const std::string& file) {
  if (file.empty() || !fs::is_regular_file(file)) return std::nullopt;
  return ConfigNode::load_file(file);
}

// A file named by `section.key` of `root`, relative to root's folder; empty if absent.
std::string sibling(const ConfigNode& root, const std::string& section, const std::string& key) {
  auto n = descend(root, section);
  if (!n || !n->has(key)) return {};
  fs::path p(n->required<std::string>(key));
  if (p.is_relative()) p = fs::path(root.file()).parent_path() / p;
  return p.string();
}

}  // namespace

const char* kind_key(msg::DeviceKind kind) { return kind == msg::DEVICE_KIND_CABLE ? "cable" : "series_elastic"; }

std::vector<std::string> check_current_limits(const CurrentLimits& l) {
  std::vector<std::string> out;
  const std::string kind = kind_key(l.kind);
  auto at_most = [&](const Limit& lo, const Limit& hi, const char* why) {
    if (!lo.known() || !hi.known() || lo.value_a <= hi.value_a) return;
    out.push_back(kind + " device: " + text(lo) + " exceeds " + text(hi) + ": " + why);
  };
  at_most(l.controller, l.supervisor,
          "the controller's saturation is above the supervisor's commanded-current limit, so the supervisor trips on "
          "a command the law considers normal (lower the first or raise the second)");
  at_most(l.supervisor, l.bridge,
          "the supervisor accepts commands the bridge clamps: a command beyond the hardware limit must trip, not be "
          "clamped silently");
  at_most(l.bridge, l.drive, "the bridge's hardware clamp is above what the drive can deliver (its rating)");
  at_most(l.bridge, l.supervisor_peak,
          "the bridge lets through a current the supervisor's measured-current limit trips on in normal operation");
  return out;
}

std::vector<std::string> check_spring_limits(const SpringLimits& l) {
  std::vector<std::string> out;
  if (!l.guard.known() || !l.sensor_range.known() || l.guard.value_m <= 0.0) return out;
  if (l.guard.value_m < l.sensor_range.value_m) return out;
  char buf[64];
  std::snprintf(buf, sizeof buf, " = %g m is not below ", l.guard.value_m);
  std::string m = "series_elastic device: " + l.guard.where + buf + l.sensor_range.where;
  std::snprintf(buf, sizeof buf, " = %g m", l.sensor_range.value_m);
  out.push_back(m + buf +
                ": the controller's spring guard would let the spring wind past what its potentiometer reads (lower "
                "the guard, or 0 to turn it off)");
  return out;
}

LimitFiles default_limit_files(const std::string& config_dir) {
  return {config_dir + "/bridge.yaml", config_dir + "/controller.yaml", config_dir + "/safety.yaml"};
}

CurrentLimits read_current_limits(const LimitFiles& files, msg::DeviceKind kind) {
  CurrentLimits l;
  l.kind = kind;
  const std::string k = kind_key(kind);
  const bool cable = kind == msg::DEVICE_KIND_CABLE;
  if (auto c = load_if_present(files.controller)) {
    if (!cable) {
      l.controller = read_limit(*c, "actuator", "current_limit_a");
    } else if (auto p = load_if_present(sibling(*c, "switched_cable", "params_file"))) {
      l.controller = read_limit(*p, "actuator", "current_limit_a");
    }
  }
  if (auto s = load_if_present(files.safety)) {
    l.supervisor = read_limit(*s, k, "commanded_current_max_a");
    l.supervisor_peak = read_limit(*s, k, "motor_current_peak_a");
  }
  if (auto b = load_if_present(files.bridge)) {
    l.bridge = read_limit(*b, "safety." + k, "hardware_current_limit_a");
    if (!cable) {
      auto sea = descend(*b, "sim_sea");
      if (sea && sea->has("preset")) {
        const std::string preset = sea->required<std::string>("preset");
        if (auto plant = load_if_present(sibling(*b, "sim_sea", "plant_file"))) {
          l.drive = read_limit(*plant, preset + ".plant.drive", "current_limit_a");
        }
      }
    } else if (auto plant = load_if_present(sibling(*b, "sim_cable", "plant_file"))) {
      l.drive = read_limit(*plant, "drive", "peak_current_a");
    }
  }
  return l;
}

SpringLimits read_spring_limits(const LimitFiles& files) {
  SpringLimits l;
  auto length = [](const Limit& x) { return Length{x.value_a, x.where}; };  // read_limit reads any number
  if (auto c = load_if_present(files.controller)) l.guard = length(read_limit(*c, "output", "spring_guard_m"));
  if (auto s = load_if_present(files.safety))
    l.sensor_range = length(read_limit(*s, kind_key(msg::DEVICE_KIND_SERIES_ELASTIC), "spring_sensor_range_m"));
  return l;
}

void enforce_current_limits(const LimitFiles& files, const SystemConfig& sys,
                            const std::vector<msg::DeviceKind>& also) {
  std::vector<msg::DeviceKind> kinds = also;
  for (const auto& d : sys.devices) kinds.push_back(d.kind);
  std::string message;
  int n = 0;
  for (const auto kind : {msg::DEVICE_KIND_SERIES_ELASTIC, msg::DEVICE_KIND_CABLE}) {
    bool used = false;
    for (const auto k : kinds) used |= k == kind;
    if (!used) continue;
    std::vector<std::string> found = check_current_limits(read_current_limits(files, kind));
    if (kind == msg::DEVICE_KIND_SERIES_ELASTIC) {
      for (auto& m : check_spring_limits(read_spring_limits(files))) found.push_back(std::move(m));
    }
    for (const auto& m : found) {
      message += "\n  " + m;
      ++n;
    }
  }
  if (n > 0) {
    throw config::ConfigError("limits contradict each other across files (" + std::to_string(n) +
                              (n == 1 ? " conflict" : " conflicts") + "):" + message);
  }
}

}  // namespace talus::limits
