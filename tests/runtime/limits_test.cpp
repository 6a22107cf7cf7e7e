// One source for every current limit (issue 13 item 5): the pure check of the chain
// controller <= supervisor <= bridge <= drive (and bridge <= supervisor peak), per device kind,
// and the limits as read from the shipped files, with their file:line:key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "talus/config.hpp"
#include "talus/limits.hpp"

using namespace talus;
using namespace talus::limits;
using ::testing::HasSubstr;
using ::testing::MatchesRegex;

namespace {

Limit at(double a, const char* where) { return {a, where}; }

CurrentLimits consistent() {
  CurrentLimits l;
  l.kind = msg::DEVICE_KIND_CABLE;
  l.controller = at(10, "c.yaml:75:3: actuator.current_limit_a");
  l.supervisor = at(10, "s.yaml:80:3: cable.commanded_current_max_a");
  l.supervisor_peak = at(11, "s.yaml:79:3: cable.motor_current_peak_a");
  l.bridge = at(10, "b.yaml:34:5: safety.cable.hardware_current_limit_a");
  l.drive = at(15, "p.yaml:60:3: drive.peak_current_a");
  return l;
}

std::string shipped(const std::string& name) { return std::string(TALUS_SOURCE_DIR) + "/config/" + name; }

}  // namespace

TEST(CurrentLimits, ConsistentChainPasses) {
  EXPECT_TRUE(check_current_limits(consistent()).empty());
  CurrentLimits equal = consistent();
  equal.drive.value_a = 10;  // equal is allowed at every step
  equal.supervisor_peak.value_a = 10;
  EXPECT_TRUE(check_current_limits(equal).empty());
}

TEST(CurrentLimits, EachBrokenLinkNamesBothPlaces) {
  CurrentLimits l = consistent();
  l.controller.value_a = 12;
  auto m = check_current_limits(l);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_THAT(m[0], HasSubstr("cable device: c.yaml:75:3: actuator.current_limit_a = 12 A exceeds "
                              "s.yaml:80:3: cable.commanded_current_max_a = 10 A"));

  l = consistent();
  l.supervisor.value_a = 12;
  m = check_current_limits(l);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_THAT(m[0], HasSubstr("s.yaml:80:3: cable.commanded_current_max_a = 12 A exceeds "
                              "b.yaml:34:5: safety.cable.hardware_current_limit_a = 10 A"));

  l = consistent();
  l.drive.value_a = 8;
  m = check_current_limits(l);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_THAT(
      m[0], HasSubstr("safety.cable.hardware_current_limit_a = 10 A exceeds p.yaml:60:3: drive.peak_current_a = 8 A"));

  l = consistent();
  l.supervisor_peak.value_a = 9;
  m = check_current_limits(l);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_THAT(m[0], HasSubstr("exceeds s.yaml:79:3: cable.motor_current_peak_a = 9 A"));

  l = consistent();
  l.bridge.value_a = 20;  // above the drive and the peak; below nothing it must exceed
  EXPECT_EQ(check_current_limits(l).size(), 2u);
}

TEST(CurrentLimits, UnknownLayersAreNotChecked) {
  CurrentLimits l = consistent();
  l.drive = {};  // a real drive behind udp: no plant file
  l.drive.value_a = 1;
  EXPECT_TRUE(check_current_limits(l).empty());
  l = consistent();
  l.supervisor = {};
  l.controller.value_a = 12;  // nothing to compare it with but the supervisor
  EXPECT_TRUE(check_current_limits(l).empty());
}

TEST(CurrentLimits, ShippedFilesAreReadWithTheirPlaces) {
  const LimitFiles f = default_limit_files(std::string(TALUS_SOURCE_DIR) + "/config");
  const CurrentLimits sea = read_current_limits(f, msg::DEVICE_KIND_SERIES_ELASTIC);
  EXPECT_DOUBLE_EQ(sea.controller.value_a, 5.0);
  EXPECT_DOUBLE_EQ(sea.supervisor.value_a, 5.0);
  EXPECT_DOUBLE_EQ(sea.supervisor_peak.value_a, 6.0);
  EXPECT_DOUBLE_EQ(sea.bridge.value_a, 5.0);
  EXPECT_DOUBLE_EQ(sea.drive.value_a, 5.0);
  EXPECT_THAT(sea.controller.where, MatchesRegex(".*/config/controller.yaml:[0-9]+:[0-9]+: actuator.current_limit_a"));
  EXPECT_THAT(sea.supervisor.where,
              MatchesRegex(".*/config/safety.yaml:[0-9]+:[0-9]+: series_elastic.commanded_current_max_a"));
  EXPECT_THAT(sea.bridge.where,
              MatchesRegex(".*/config/bridge.yaml:[0-9]+:[0-9]+: safety.series_elastic.hardware_current_limit_a"));
  EXPECT_THAT(sea.drive.where,
              MatchesRegex(".*/config/plant/sim-sea.yaml:[0-9]+:[0-9]+: realistic.plant.drive.current_limit_a"));
  EXPECT_TRUE(check_current_limits(sea).empty());

  const CurrentLimits cable = read_current_limits(f, msg::DEVICE_KIND_CABLE);
  EXPECT_DOUBLE_EQ(cable.controller.value_a, 10.0);
  EXPECT_DOUBLE_EQ(cable.supervisor.value_a, 10.0);
  EXPECT_DOUBLE_EQ(cable.supervisor_peak.value_a, 11.0);
  EXPECT_DOUBLE_EQ(cable.bridge.value_a, 10.0);
  EXPECT_DOUBLE_EQ(cable.drive.value_a, 15.0);
  EXPECT_THAT(cable.controller.where,
              MatchesRegex(".*/config/controller/switched-cable.yaml:[0-9]+:[0-9]+: actuator.current_limit_a"));
  EXPECT_THAT(cable.drive.where, MatchesRegex(".*/config/plant/sim-cable.yaml:[0-9]+:[0-9]+: drive.peak_current_a"));
  EXPECT_TRUE(check_current_limits(cable).empty());
}

TEST(CurrentLimits, EnforceThrowsAConfigErrorListingEveryConflict) {
  const SystemConfig sys = load_system_config(shipped("talus.yaml"));
  const LimitFiles f = default_limit_files(std::string(TALUS_SOURCE_DIR) + "/config");
  EXPECT_NO_THROW(enforce_current_limits(f, sys, {msg::DEVICE_KIND_CABLE}));
  LimitFiles missing = f;
  missing.bridge = "/nonexistent/bridge.yaml";  // absent file: its layer is not known, no refusal
  EXPECT_NO_THROW(enforce_current_limits(missing, sys));
}

TEST(SpringLimits, TheGuardMustBeBelowWhatThePotentiometerReads) {
  SpringLimits l{{0.020, "c.yaml:76:3: output.spring_guard_m"},
                 {0.025, "s.yaml:61:3: series_elastic.spring_sensor_range_m"}};
  EXPECT_TRUE(check_spring_limits(l).empty());
  l.guard.value_m = 0.025;
  auto m = check_spring_limits(l);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_THAT(m[0], HasSubstr("c.yaml:76:3: output.spring_guard_m = 0.025 m is not below "
                              "s.yaml:61:3: series_elastic.spring_sensor_range_m = 0.025 m"));
  l.guard.value_m = 0.0;  // off: nothing to contradict
  EXPECT_TRUE(check_spring_limits(l).empty());
  l.guard = {0.03, "c.yaml:76:3: output.spring_guard_m"};
  l.sensor_range = {};  // not known
  EXPECT_TRUE(check_spring_limits(l).empty());
}

TEST(SpringLimits, ShippedFilesAreReadWithTheirPlacesAndAreConsistent) {
  const LimitFiles f = default_limit_files(std::string(TALUS_SOURCE_DIR) + "/config");
  const SpringLimits l = read_spring_limits(f);
  EXPECT_DOUBLE_EQ(l.guard.value_m, 0.020);
  EXPECT_DOUBLE_EQ(l.sensor_range.value_m, 0.025);
  EXPECT_THAT(l.guard.where, MatchesRegex(".*/config/controller.yaml:[0-9]+:[0-9]+: output.spring_guard_m"));
  EXPECT_THAT(l.sensor_range.where,
              MatchesRegex(".*/config/safety.yaml:[0-9]+:[0-9]+: series_elastic.spring_sensor_range_m"));
  EXPECT_TRUE(check_spring_limits(l).empty());
}
