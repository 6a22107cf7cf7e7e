// config/plant/sim-cable.yaml and config/controller/switched-cable.yaml mirror the parameter
// structs 1:1 (every key present, no extra key) and hold the C++ defaults.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>

#include "talus/cable_law/gain_conditions.hpp"
#include "talus/cable_law/params_fields.hpp"
#include "talus/cable_plant/params_fields.hpp"

namespace {

YAML::Node lookup(const YAML::Node& root, const std::string& path) {
  std::stringstream ss(path);
  std::string key;
  YAML::Node node;
  node.reset(root);
  while (std::getline(ss, key, '.')) {
    if (!node.IsMap() || !node[key]) return YAML::Node(YAML::NodeType::Undefined);
    node.reset(node[key]);
  }
  return node;
}

void collect_leaves(const YAML::Node& node, const std::string& prefix, std::set<std::string>& out) {
  for (const auto& kv : node) {
    const std::string key = prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>();
    if (kv.second.IsMap()) {
      collect_leaves(kv.second, key, out);
    } else {
      out.insert(key);
    }
  }
}

// Loads every field from YAML (all a process-layer loader has to do) and records the keys.
struct Loader {
  YAML::Node root;
  std::set<std::string>* seen;
  template <class T, class... Bounds>
  void operator()(const char* path, T& field, const Bounds&...) {
    seen->insert(path);
    const YAML::Node n = lookup(root, path);
    ASSERT_TRUE(n.IsDefined() && n.IsScalar()) << "missing key " << path;
    if constexpr (std::is_same_v<T, talus::sim::VelocityOrder>) {
      ASSERT_TRUE(talus::sim::parse(n.as<std::string>().c_str(), field)) << path;
    } else {
      field = n.as<T>();
    }
  }
};

// Collects (path, value) of a parameter set as strings with full precision for comparison.
struct Dump {
  std::vector<std::pair<std::string, double>>* out;
  template <class T, class... Bounds>
  void operator()(const char* path, const T& field, const Bounds&...) {
    if constexpr (std::is_same_v<T, talus::sim::VelocityOrder>) {
      out->emplace_back(path, static_cast<double>(field));
    } else {
      out->emplace_back(path, static_cast<double>(field));
    }
  }
};

template <class Params>
void check_file(const char* relative_path) {
  const YAML::Node root = YAML::LoadFile(std::string(TALUS_SOURCE_DIR) + "/" + relative_path);
  Params loaded;
  std::set<std::string> seen;
  for_each_field(loaded, Loader{root, &seen});
  std::set<std::string> in_file;
  collect_leaves(root, "", in_file);
  for (const auto& k : in_file) EXPECT_TRUE(seen.count(k)) << relative_path << ": key " << k << " is not a field";
  for (const auto& k : seen) EXPECT_TRUE(in_file.count(k)) << relative_path << ": field " << k << " missing";

  const Params defaults{};
  std::vector<std::pair<std::string, double>> a, b;
  for_each_field(loaded, Dump{&a});
  for_each_field(defaults, Dump{&b});
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i].second, b[i].second, 1e-12 * std::max(1.0, std::abs(b[i].second)))
        << relative_path << ": " << a[i].first << " differs from the C++ default";
  }
}

}  // namespace

TEST(CableConfig, PlantYamlMirrorsCablePlantParams) {
  check_file<talus::cable_plant::CablePlantParams>("config/plant/sim-cable.yaml");
}

TEST(CableConfig, ControllerYamlMirrorsSwitchedCableParams) {
  check_file<talus::cable_law::SwitchedCableParams>("config/controller/switched-cable.yaml");
  const YAML::Node root = YAML::LoadFile(std::string(TALUS_SOURCE_DIR) + "/config/controller/switched-cable.yaml");
  talus::cable_law::SwitchedCableParams p;
  std::set<std::string> seen;
  for_each_field(p, Loader{root, &seen});
  const auto g = talus::cable_law::check_gain_conditions(p);
  EXPECT_TRUE(g.ok) << g.message;
}
