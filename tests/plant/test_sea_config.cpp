// config/plant/sim-sea.yaml mirrors SeaSimParams 1:1 and its presets equal the C++ presets.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>

#include "talus/sim/sea_params_fields.hpp"

using namespace talus::sim;

namespace {

YAML::Node lookup(const YAML::Node& root, const std::string& path) {
  std::stringstream ss(path);
  std::string key;
  YAML::Node node;
  node.reset(root);  // yaml-cpp: operator= would assign *into* the node, reset() rebinds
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

// Loads a preset with for_each_field (this is all a config loader needs to do).
struct Loader {
  YAML::Node root;
  std::set<std::string>* seen;
  template <class T>
  void operator()(const char* path, T& field) {
    seen->insert(path);
    const YAML::Node n = lookup(root, path);
    ASSERT_TRUE(n.IsDefined() && n.IsScalar()) << "missing key " << path;
    if constexpr (std::is_same_v<T, SeaInputMode> || std::is_same_v<T, VelocityOrder>) {
      ASSERT_TRUE(parse(n.as<std::string>().c_str(), field)) << path;
    } else {
      field = n.as<T>();
    }
  }
};

// Compares two parameter sets field by field.
void expect_equal(const SeaSimParams& a, const SeaSimParams& b, const char* preset) {
  SeaSimParams copy = b;
  // Visit both in lockstep: collect b's values by path, then compare a's.
  std::map<std::string, std::string> values;
  for_each_field(copy, [&](const char* path, auto& f) {
    std::ostringstream os;
    os.precision(17);
    if constexpr (std::is_enum_v<std::decay_t<decltype(f)>>) {
      os << to_string(f);
    } else {
      os << f;
    }
    values[path] = os.str();
  });
  SeaSimParams ca = a;
  for_each_field(ca, [&](const char* path, auto& f) {
    std::ostringstream os;
    os.precision(17);
    if constexpr (std::is_enum_v<std::decay_t<decltype(f)>>) {
      os << to_string(f);
    } else {
      os << f;
    }
    EXPECT_EQ(os.str(), values[path]) << preset << ": " << path;
  });
}

YAML::Node load_shipped_sea_yaml() {
  return YAML::LoadFile(std::string(TALUS_SOURCE_DIR) + "/config/plant/sim-sea.yaml");
}

}  // namespace

TEST(SeaConfig, EveryKeyIsAFieldAndEveryFieldAKey) {
  const YAML::Node file = load_shipped_sea_yaml();
  for (const char* preset : {"thesis", "realistic"}) {
    ASSERT_TRUE(file[preset]) << preset;
    std::set<std::string> fields, leaves;
    SeaSimParams p;
    for_each_field(p, Loader{file[preset], &fields});
    collect_leaves(file[preset], "", leaves);
    EXPECT_EQ(fields, leaves) << preset;
  }
}

TEST(SeaConfig, PresetsInYamlEqualCppPresets) {
  const YAML::Node file = load_shipped_sea_yaml();
  SeaSimParams thesis, realistic;
  std::set<std::string> seen;
  for_each_field(thesis, Loader{file["thesis"], &seen});
  for_each_field(realistic, Loader{file["realistic"], &seen});
  expect_equal(thesis, sea_thesis_preset(), "thesis");
  expect_equal(realistic, sea_realistic_preset(), "realistic");
  EXPECT_STREQ(validate(thesis.plant), "");
  EXPECT_STREQ(validate(realistic.plant), "");
}
