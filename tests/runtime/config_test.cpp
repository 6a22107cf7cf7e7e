// Each kind of bad configuration gives its own precise message: file, line, key path, what.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "talus/config.hpp"
#include "talus/system_config.hpp"

using talus::config::ConfigError;
using talus::config::ConfigNode;
using talus::config::Range;
using ::testing::HasSubstr;

namespace {

std::string error_of(const std::string& yaml, const std::function<void(const ConfigNode&)>& read) {
  try {
    const ConfigNode root = ConfigNode::load_string(yaml, "bridge.yaml");
    read(root);
    root.finish();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void read_bridge(const ConfigNode& root) {
  const auto b = root.child("bridge");
  b.required<int>("watchdog_ms", Range<int>{1, 1000});
  b.required<double>("current_limit_a", Range<double>{0.0, 20.0});
  b.optional<bool>("lockstep", false);
  b.required_choice("backend", {"sim-sea", "sim-cable", "replay", "udp"});
}

const char* kGood =
    "bridge:\n"
    "  watchdog_ms: 5\n"
    "  current_limit_a: 3.0\n"
    "  backend: sim-sea\n";

}  // namespace

TEST(Config, GoodFileReadsTypedValues) {
  const ConfigNode root = ConfigNode::load_string(kGood, "bridge.yaml");
  const auto b = root.child("bridge");
  EXPECT_EQ(b.required<int>("watchdog_ms"), 5);
  EXPECT_DOUBLE_EQ(b.required<double>("current_limit_a"), 3.0);
  EXPECT_EQ(b.optional<bool>("lockstep", true), true);
  EXPECT_EQ(b.required_choice("backend", {"sim-sea", "udp"}), "sim-sea");
  EXPECT_NO_THROW(root.finish());
}

TEST(Config, UnknownKeyNamesFileLineAndSuggests) {
  const std::string e = error_of(std::string(kGood) + "  wachdog_ms: 7\n", read_bridge);
  EXPECT_EQ(e, "bridge.yaml:5:3: bridge.wachdog_ms: unknown key (did you mean 'watchdog_ms'?)");
}

TEST(Config, UnknownTopLevelKey) {
  const std::string e = error_of(std::string(kGood) + "extra: 1\n", read_bridge);
  EXPECT_EQ(e, "bridge.yaml:5:1: extra: unknown key");
}

TEST(Config, WrongTypeNamesExpectedType) {
  const std::string e = error_of("bridge:\n  watchdog_ms: fast\n  current_limit_a: 3\n  backend: udp\n", read_bridge);
  EXPECT_EQ(e, "bridge.yaml:2:16: bridge.watchdog_ms: expected an integer, got 'fast'");
}

TEST(Config, FloatWhereIntegerExpected) {
  const std::string e = error_of("bridge:\n  watchdog_ms: 2.5\n  current_limit_a: 3\n  backend: udp\n", read_bridge);
  EXPECT_EQ(e, "bridge.yaml:2:16: bridge.watchdog_ms: expected an integer, got '2.5'");
}

TEST(Config, ListWhereNumberExpected) {
  const std::string e = error_of("bridge:\n  watchdog_ms: [1, 2]\n  current_limit_a: 3\n  backend: udp\n", read_bridge);
  EXPECT_EQ(e, "bridge.yaml:2:16: bridge.watchdog_ms: expected an integer, got a list");
}

TEST(Config, OutOfRangeShowsRange) {
  const std::string e = error_of("bridge:\n  watchdog_ms: 5\n  current_limit_a: 35\n  backend: udp\n", read_bridge);
  EXPECT_EQ(e, "bridge.yaml:3:20: bridge.current_limit_a: 35 is out of range [0, 20]");
}

TEST(Config, NonFiniteNumberRejected) {
  const std::string e = error_of("bridge:\n  watchdog_ms: 5\n  current_limit_a: .nan\n  backend: udp\n", read_bridge);
  EXPECT_EQ(e, "bridge.yaml:3:20: bridge.current_limit_a: expected a finite number, got '.nan'");
}

TEST(Config, MissingRequiredKeyPointsAtParent) {
  const std::string e = error_of("bridge:\n  watchdog_ms: 5\n  backend: udp\n", read_bridge);
  EXPECT_EQ(e, "bridge.yaml:2:3: bridge: missing required key 'current_limit_a'");
}

TEST(Config, MissingSection) {
  const std::string e = error_of("other: 1\n", read_bridge);
  EXPECT_EQ(e, "bridge.yaml:1:1: (top level): missing required key 'bridge'");
}

TEST(Config, EmptyValue) {
  const std::string e = error_of("bridge:\n  watchdog_ms:\n  current_limit_a: 3\n  backend: udp\n", read_bridge);
  EXPECT_EQ(e, "bridge.yaml:2:3: bridge.watchdog_ms: has no value");
}

TEST(Config, BadChoiceListsValidOnes) {
  const std::string e = error_of("bridge:\n  watchdog_ms: 5\n  current_limit_a: 3\n  backend: can\n", read_bridge);
  EXPECT_EQ(e, "bridge.yaml:4:12: bridge.backend: 'can' is not one of: sim-sea, sim-cable, replay, udp");
}

TEST(Config, BooleanMustBeTrueOrFalse) {
  const std::string e = error_of(std::string(kGood) + "  lockstep: maybe\n", read_bridge);
  EXPECT_EQ(e, "bridge.yaml:5:13: bridge.lockstep: expected a boolean (true/false), got 'maybe'");
}

TEST(Config, DuplicateKeyRejected) {
  const std::string e = error_of(std::string(kGood) + "  watchdog_ms: 9\n", read_bridge);
  EXPECT_EQ(e, "bridge.yaml:5:3: bridge.watchdog_ms: duplicate key");
}

TEST(Config, SyntaxErrorHasLine) {
  const std::string e = error_of("bridge:\n  watchdog_ms: [1, 2\n", read_bridge);
  EXPECT_THAT(e, HasSubstr("bridge.yaml:"));
  EXPECT_THAT(e, HasSubstr("YAML syntax error"));
}

TEST(Config, TopLevelMustBeMapping) {
  EXPECT_EQ(error_of("- 1\n- 2\n", read_bridge),
            "bridge.yaml:1:1: expected a YAML mapping at the top level, got a list");
  EXPECT_EQ(error_of("", read_bridge), "bridge.yaml: the file is empty; expected a YAML mapping");
}

TEST(Config, ListLengthAndItems) {
  auto read = [](const ConfigNode& r) { r.required_list("poles", 3, 3, Range<double>{-1e6, 0.0}); };
  EXPECT_EQ(error_of("poles: [-1, -2]\n", read), "bridge.yaml:1:8: poles: expected 3 numbers, got 2");
  EXPECT_EQ(error_of("poles: [-1, 2, -3]\n", read), "bridge.yaml:1:13: poles[1]: 2 is out of range [-1e+06, 0]");
  EXPECT_EQ(error_of("poles: [-1, x, -3]\n", read), "bridge.yaml:1:13: poles[1]: expected a number, got 'x'");
}

TEST(Config, MissingFile) {
  try {
    ConfigNode::load_file("/nonexistent/talus.yaml");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/talus.yaml: cannot open configuration file");
  }
}

TEST(Config, UnknownKeyInsideListItem) {
  auto read = [](const ConfigNode& r) {
    for (const auto& d : r.child_list("devices")) d.required<std::string>("name");
  };
  EXPECT_EQ(error_of("devices:\n  - name: left\n    knd: cable\n", read),
            "bridge.yaml:3:5: devices[0].knd: unknown key");
}

// The shipped system configuration must load as is.
TEST(SystemConfig, ShippedFileLoads) {
  const auto s = talus::load_system_config(std::string(TALUS_SOURCE_DIR) + "/config/talus.yaml");
  EXPECT_GE(s.domain_id, 0);
  EXPECT_TRUE(std::filesystem::exists(s.dds_profiles));
  ASSERT_FALSE(s.devices.empty());
  EXPECT_EQ(s.devices[0].name, "left");
}

TEST(SystemConfig, EnvironmentDomainOverridesAndIsValidated) {
  const std::string file = std::string(TALUS_SOURCE_DIR) + "/config/talus.yaml";
  setenv("TALUS_DOMAIN_ID", "42", 1);
  EXPECT_EQ(talus::load_system_config(file).domain_id, 42);
  EXPECT_EQ(talus::load_system_config(file, 7).domain_id, 7);
  setenv("TALUS_DOMAIN_ID", "300", 1);
  EXPECT_THROW(talus::load_system_config(file), ConfigError);
  unsetenv("TALUS_DOMAIN_ID");
}

TEST(SystemConfig, DuplicateDeviceRejected) {
  const auto dir = std::filesystem::temp_directory_path() / "talus-sys-test";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(std::string(TALUS_SOURCE_DIR) + "/config/fastdds_profiles.xml", dir / "p.xml",
                             std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir / "talus.yaml") << "domain_id: 1\ndds_profiles: p.xml\nparticipant_profile: x\n"
                                       "devices:\n  - {name: left, kind: cable}\n  - {name: left, kind: cable}\n";
  try {
    talus::load_system_config((dir / "talus.yaml").string());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("talus.yaml:6:"));
    EXPECT_THAT(e.what(), HasSubstr("devices[1].name: device 'left' is listed twice"));
  }
}

// Rebinding a view must not write into the YAML tree (yaml-cpp's Node::operator= would).
TEST(Config, AssigningViewsLeavesTheTreeIntact) {
  const ConfigNode root = ConfigNode::load_string("a:\n  b:\n    c: 1\n  d: 2\n", "t.yaml");
  ConfigNode n = root;
  n = n.child("a");
  n = n.child("b");
  EXPECT_EQ(n.required<int>("c"), 1);
  EXPECT_EQ(root.child("a").required<int>("d"), 2);
  EXPECT_NO_THROW(root.finish());
}

// A rig profile (config/rigs/<name>.yaml) replaces talus.yaml's devices; --rig wins over TALUS_RIG.
TEST(SystemConfig, ARigProfileReplacesTheDevices) {
  const std::string file = std::string(TALUS_SOURCE_DIR) + "/config/talus.yaml";
  const auto plain = talus::load_system_config(file);
  ASSERT_EQ(plain.devices.size(), 1u);
  EXPECT_EQ(plain.devices[0].kind, talus::msg::DEVICE_KIND_SERIES_ELASTIC);
  EXPECT_TRUE(plain.rig.empty());
  const auto cable = talus::load_system_config(file, -1, "cable");
  ASSERT_EQ(cable.devices.size(), 1u);
  EXPECT_EQ(cable.devices[0].name, "left");
  EXPECT_EQ(cable.devices[0].kind, talus::msg::DEVICE_KIND_CABLE);
  EXPECT_THAT(cable.rig_file, HasSubstr("/config/rigs/cable.yaml"));
  setenv("TALUS_RIG", "bilateral-mixed", 1);
  const auto mixed = talus::load_system_config(file);
  ASSERT_EQ(mixed.devices.size(), 2u);
  EXPECT_EQ(mixed.devices[0].kind, talus::msg::DEVICE_KIND_SERIES_ELASTIC);
  EXPECT_EQ(mixed.devices[1].name, "right");
  EXPECT_EQ(mixed.devices[1].kind, talus::msg::DEVICE_KIND_CABLE);
  EXPECT_EQ(talus::load_system_config(file, -1, "cable").devices.size(), 1u) << "--rig wins over TALUS_RIG";
  setenv("TALUS_RIG", "treadmill", 1);
  try {
    talus::load_system_config(file);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("rig 'treadmill': no file "));
    EXPECT_THAT(e.what(), HasSubstr("(rigs: "));
    EXPECT_THAT(e.what(), HasSubstr("cable"));
  }
  unsetenv("TALUS_RIG");
}
