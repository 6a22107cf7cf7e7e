// config/safety.yaml (validated like every config: file:line:key errors) and the event log
// (fsync'd JSON lines; what a restarted supervisor restores from it).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "event_log.hpp"
#include "safety_config.hpp"
#include "talus/safety/names.hpp"

using namespace talus;
using namespace talus::supervisor;
using ::testing::HasSubstr;
using ::testing::MatchesRegex;

namespace {

std::string src(const std::string& rel) { return std::string(TALUS_SOURCE_DIR) + "/" + rel; }

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

SystemConfig system_config() { return load_system_config(src("config/talus.yaml"), 0); }

// config/safety.yaml with `from` replaced by `to` (must occur).
std::string edited(const std::string& from, const std::string& to) {
  std::string text = read(src("config/safety.yaml"));
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

std::string error_of(const std::string& text) {
  try {
    load_safety_config_string(text, "safety.yaml", system_config());
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string temp_path(const std::string& stem) {
  return "/tmp/talus-" + stem + "-" + std::to_string(getpid()) + "-" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".jsonl";
}

constexpr int64_t kReal = 1'800'000'000'000'000'000;

safety::SupervisorParams one_device() {
  safety::SupervisorParams p;
  p.devices[0] = {true, msg::DEVICE_KIND_SERIES_ELASTIC};
  return p;
}

}  // namespace

TEST(SafetyConfig, ShippedFileLoadsAndMatchesTheDocumentedDefaults) {
  const SafetyConfig c = load_safety_config(src("config/safety.yaml"), system_config());
  const auto& s = c.params.series_elastic;
  const auto d = safety::series_elastic_defaults();
  EXPECT_NEAR(s.ankle.min_rad, d.ankle.min_rad, 1e-12);
  EXPECT_NEAR(s.ankle.max_rad, d.ankle.max_rad, 1e-12);
  EXPECT_NEAR(s.ankle.warn_band_rad, d.ankle.warn_band_rad, 1e-12);
  EXPECT_EQ(s.ankle_velocity_max_radps, d.ankle_velocity_max_radps);
  EXPECT_EQ(s.motor_current_peak_a, d.motor_current_peak_a);
  EXPECT_EQ(s.commanded_current_max_a, d.commanded_current_max_a);
  EXPECT_EQ(s.thermal.nominal_current_a, 5.77) << "maxon RE 40 148877, data sheet line 6";
  EXPECT_EQ(s.thermal.time_constant_s, 41.6) << "data sheet line 19";
  EXPECT_EQ(s.thermal.trip_fraction, d.thermal.trip_fraction);
  EXPECT_EQ(s.thermal.rearm_fraction, d.thermal.rearm_fraction);
  EXPECT_EQ(s.thermal.initial_fraction, d.thermal.initial_fraction);
  EXPECT_EQ(s.heel_lever_m, 0.086) << "thesis Appendix C line 133";
  EXPECT_EQ(s.spring_deflection_max_m, 0.5 * 0.084) << "50 % of the 84 mm free length";
  EXPECT_EQ(s.spring_sensor_range_m, d.spring_sensor_range_m);
  EXPECT_EQ(s.transmission_min_m, d.transmission_min_m);
  EXPECT_EQ(s.transmission_max_m, d.transmission_max_m);
  EXPECT_EQ(s.stuck.window_s, d.stuck.window_s);
  EXPECT_EQ(s.stuck.min_motor_travel, d.stuck.min_motor_travel);
  const auto cd = safety::cable_defaults();
  EXPECT_EQ(c.params.cable.cable_tension_max_n, cd.cable_tension_max_n);
  EXPECT_EQ(c.params.cable.thermal.nominal_current_a, cd.thermal.nominal_current_a);
  EXPECT_EQ(c.params.cable.thermal.nominal_current_a, 3.29) << "maxon EC 45 flat 70 W 651615, data sheet line 6";
  EXPECT_EQ(c.params.cable.thermal.time_constant_s, cd.thermal.time_constant_s);
  EXPECT_EQ(c.params.cable.commanded_current_max_a, cd.commanded_current_max_a);
  EXPECT_EQ(c.params.cable.motor_current_peak_a, cd.motor_current_peak_a);
  const safety::TimingLimits t;
  EXPECT_EQ(c.params.timing.sample_stale_ns, t.sample_stale_ns);
  EXPECT_EQ(c.params.timing.command_stale_ns, t.command_stale_ns);
  EXPECT_EQ(c.params.timing.command_max_age_samples, t.command_max_age_samples);
  EXPECT_EQ(c.params.timing.heartbeat_timeout_ns, t.heartbeat_timeout_ns);
  EXPECT_EQ(c.params.timing.deadline_ns, t.deadline_ns);
  EXPECT_EQ(c.params.timing.deadline_window_ns, t.deadline_window_ns);
  EXPECT_EQ(c.params.timing.deadline_misses_max, t.deadline_misses_max);
  EXPECT_EQ(c.params.timing.liveliness_hold_ns, t.liveliness_hold_ns);
  EXPECT_EQ(c.params.timing.max_request_age_ns, t.max_request_age_ns);
  EXPECT_GE(c.tick_hz, 100.0);
  EXPECT_GT(c.restart_delay_ns, 3'000'000'000) << "beyond the 3 s participant lease of fastdds_profiles.xml";
  ASSERT_EQ(c.params.required.size(), 2u);
  EXPECT_EQ(c.params.required[0].role, msg::ROLE_BRIDGE);
  EXPECT_EQ(c.params.required[1].role, msg::ROLE_CONTROLLER);
  // Relative to the file's folder: config/../trials/.
  EXPECT_EQ(c.event_log, std::filesystem::path(src("trials/safety-events.jsonl")).lexically_normal().string());
}

TEST(SafetyConfig, ErrorsNameFileLineAndKey) {
  EXPECT_THAT(
      error_of(edited("ankle_angle_max_deg: 15.0", "ankle_angle_max_deg: -30.0")),
      MatchesRegex("safety.yaml:[0-9]+:[0-9]+: series_elastic.ankle_angle_max_deg: must be above ankle_angle_min_deg"));
  EXPECT_THAT(error_of(edited("tick_hz: 200", "tick_hz: 50")),
              MatchesRegex("safety.yaml:[0-9]+:[0-9]+: tick_hz: 50 is out of range \\[100, 2000\\]"));
  EXPECT_THAT(error_of(edited("    nominal_current_a: 5.77", "    nominal_currnt_a: 5.77")),
              HasSubstr("missing required key 'nominal_current_a'"));
  EXPECT_THAT(
      error_of(edited("  sample_stale_ms: 100", "  sample_stale_ms: 100\n  sample_stale_msx: 20")),
      MatchesRegex(
          ".*safety.yaml:[0-9]+:[0-9]+: timing.sample_stale_msx: unknown key \\(did you mean 'sample_stale_ms'\\?\\)"));
  EXPECT_THAT(error_of(edited("    rearm_fraction: 0.8       #", "    rearm_fraction: 1.5       #")),
              HasSubstr("series_elastic.motor_thermal.rearm_fraction: must be below trip_fraction"));
  EXPECT_THAT(error_of(edited("  required: []", "  required:\n    - role: bridge\n      instance: right")),
              HasSubstr("processes.required[0].instance: 'right' is not a device of this rig"));
  EXPECT_THAT(error_of(edited("  required: []", "  required: [{role: supervisor, instance: x}]")),
              HasSubstr("'supervisor' is not one of: bridge, controller, recorder, dashboard"));
  EXPECT_THAT(error_of(edited("  required: []", "  required: [{role: bridge, instance: left}]")),
              HasSubstr("bridge left is listed twice"));
  EXPECT_THAT(error_of(edited("ankle_angle_warn_band_deg: 1.0   #", "ankle_angle_warn_band_deg: 25.0   #")),
              HasSubstr("leaves no room between the angle limits"));
  EXPECT_THAT(error_of(edited("event_log: ../trials/safety-events.jsonl", "event_log: \"\"")),
              HasSubstr("event_log: must name a file"));
}

TEST(SafetyConfig, OperatorOriginsAreRequiredAndChecked) {
  const SafetyConfig c = load_safety_config(src("config/safety.yaml"), system_config());
  EXPECT_TRUE(c.operator_origins.this_host) << "the shipped file: requests from this machine only";
  EXPECT_TRUE(c.operator_origins.networks.empty());
  EXPECT_THAT(error_of(edited("  allowed_origins: [this-host]", "  allowed_origins: [this-host, 10.1.2.0/33]")),
              MatchesRegex("safety.yaml:[0-9]+:[0-9]+: operator_requests.allowed_origins\\[1\\]: '10.1.2.0/33': the "
                           "prefix length must be 0..32"));
  EXPECT_THAT(
      error_of(edited("  allowed_origins: [this-host]", "  allowed_origins: []")),
      MatchesRegex("safety.yaml:[0-9]+:[0-9]+: operator_requests.allowed_origins: expected 1 to 64 entries, got 0"));
  EXPECT_THAT(error_of(edited("  allowed_origins: [this-host]", "  allowed_origins: this-host")),
              HasSubstr("operator_requests.allowed_origins: expected a list of strings"));
  EXPECT_THAT(error_of(edited("  allowed_origins: [this-host]", "  allowed_origin: [this-host]")),
              HasSubstr("missing required key 'allowed_origins'"));
  const SafetyConfig lab = load_safety_config_string(
      edited("  allowed_origins: [this-host]", "  allowed_origins: [192.168.10.0/24]"), "safety.yaml", system_config());
  EXPECT_FALSE(lab.operator_origins.this_host);
  ASSERT_EQ(lab.operator_origins.networks.size(), 1u);
}

TEST(SafetyConfig, EveryDeviceNeedsItsBridge) {
  const std::string text = edited("required_per_device: [bridge, controller]", "required_per_device: [controller]");
  EXPECT_THAT(error_of(text), HasSubstr("no bridge listed for device 'left'"));
}

TEST(EventLog, AppendsOneFsyncedLinePerRecord) {
  const std::string path = temp_path("evlog");
  std::filesystem::remove(path);
  {
    EventLog log(path);
    EXPECT_TRUE(log.append({{"kind", "transition"}, {"state", "DISARMED"}, {"latched", nlohmann::json::array()}}));
    EXPECT_TRUE(log.append({{"kind", "stop"}, {"state", "DISARMED"}, {"latched", nlohmann::json::array()}}));
  }
  std::ifstream in(path);
  std::string a, b, c;
  std::getline(in, a);
  std::getline(in, b);
  EXPECT_FALSE(std::getline(in, c));
  EXPECT_EQ(nlohmann::json::parse(a).at("kind"), "transition");
  EXPECT_EQ(nlohmann::json::parse(b).at("kind"), "stop");
  std::filesystem::remove(path);
}

TEST(EventLog, WriteFailureIsReportedNotHidden) {
  EventLog log("/dev/full");
  EXPECT_FALSE(log.append({{"kind", "transition"}}));
  EXPECT_THAT(log.error(), HasSubstr("No space left on device"));
}

TEST(EventLog, UncreatableFolderIsAConfigurationError) {
  try {
    EventLog log("/proc/talus-no/such/folder/log.jsonl");
    FAIL() << "opened";
  } catch (const config::ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot"));
  }
}

TEST(EventLog, TripsRoundTripIncludingNonFiniteValues) {
  safety::Trip t =
      safety::make_trip(msg::TRIP_NON_FINITE, msg::DEVICE_RIGHT, NAN, 0.0, 123, 456, "sample right: x is nan");
  const safety::Trip back = trip_from_json(nlohmann::json::parse(trip_to_json(t).dump()));
  EXPECT_EQ(back.reason, t.reason);
  EXPECT_EQ(back.device_id, msg::DEVICE_RIGHT);
  EXPECT_TRUE(std::isnan(back.value));
  EXPECT_EQ(back.time_ns, 123);
  EXPECT_EQ(back.sample_sequence_number, 456u);
  EXPECT_STREQ(back.detail.data(), t.detail.data());
}

namespace {

std::string line(const std::string& kind, const std::string& state, const std::string& latched = "[]",
                 const std::string& extra = "") {
  return R"({"kind":")" + kind + R"(","time_ns":)" + std::to_string(kReal - 1'000'000'000) + R"(,"pid":1,"state":")" +
         state + R"(","latched":)" + latched + extra + "}\n";
}
const std::string kAngleTrip =
    R"J([{"reason":"ANKLE_ANGLE","device":"left","value":-0.5,"limit":-0.436,"time_ns":5,"sample_seq":77,"detail":"ankle angle -28.6 deg < -25.0 deg (left)"}])J";

safety::Restored restore(const std::string& content, std::string* note = nullptr) {
  const std::string path = "/tmp/talus-restore-" + std::to_string(getpid()) + ".jsonl";
  std::ofstream(path) << content;
  const auto r = restore_from_log(path, kReal, one_device());
  std::filesystem::remove(path);
  if (note) *note = r.note;
  return r.restored;
}

}  // namespace

TEST(EventLogRestore, NothingToRestore) {
  EXPECT_EQ(restore_from_log("/tmp/talus-no-such-log.jsonl", kReal, one_device()).restored.state,
            msg::SAFETY_STATE_DISARMED);
  EXPECT_EQ(restore("").state, msg::SAFETY_STATE_DISARMED);
  EXPECT_EQ(restore_from_log("/dev/null", kReal, one_device()).restored.state, msg::SAFETY_STATE_DISARMED)
      << "not a regular file";
  EXPECT_EQ(restore(line("transition", "ARMED") + line("transition", "DISARMED") + line("stop", "DISARMED")).state,
            msg::SAFETY_STATE_DISARMED);
}

TEST(EventLogRestore, LatchedStateSurvivesARestart) {
  const auto r = restore(line("transition", "TRIPPED", kAngleTrip) + line("stop", "TRIPPED", kAngleTrip));
  EXPECT_EQ(r.state, msg::SAFETY_STATE_TRIPPED);
  ASSERT_EQ(r.latched.size(), 1u);
  EXPECT_EQ(r.latched[0].reason, msg::TRIP_ANKLE_ANGLE);
  EXPECT_EQ(r.latched[0].sample_sequence_number, 77u);
}

TEST(EventLogRestore, DiedWhileArmedIsSupervisorLost) {
  std::string note;
  const auto r = restore(line("transition", "DISARMED") + line("transition", "ARMED"), &note);
  EXPECT_EQ(r.state, msg::SAFETY_STATE_ESTOPPED);
  ASSERT_EQ(r.latched.size(), 1u);
  EXPECT_EQ(r.latched[0].reason, msg::TRIP_SUPERVISOR_LOST);
  EXPECT_THAT(note, HasSubstr("lost while ARMED"));
  std::string path = "/tmp/talus-restore-unclean-" + std::to_string(getpid()) + ".jsonl";
  std::ofstream(path) << line("transition", "DISARMED");
  EXPECT_TRUE(restore_from_log(path, kReal, one_device()).unclean_end) << "died DISARMED: still unclean";
  std::ofstream(path) << line("stop", "DISARMED");
  EXPECT_FALSE(restore_from_log(path, kReal, one_device()).unclean_end);
  std::filesystem::remove(path);
  // A line cut off by the crash does not hide the record before it.
  const auto cut = restore(line("transition", "ARMED") + R"({"kind":"transition","time_ns":12,"st)");
  EXPECT_EQ(cut.state, msg::SAFETY_STATE_ESTOPPED);
  EXPECT_EQ(cut.latched[0].reason, msg::TRIP_SUPERVISOR_LOST);
}

TEST(EventLogRestore, UnreadableLogMeansUnknownStateMeansLatched) {
  const auto r = restore("garbage\nmore garbage\n");
  EXPECT_EQ(r.state, msg::SAFETY_STATE_ESTOPPED);
  EXPECT_EQ(r.latched[0].reason, msg::TRIP_SUPERVISOR_LOST);
}

TEST(EventLogRestore, WindingLoadCoolsOverTheDowntime) {
  // Stopped 1 s before kReal with load 0.9: restored 0.9 exp(-1 / 41.6).
  const auto r = restore(line("stop", "DISARMED", "[]", R"(,"thermal":{"left":0.9,"right":0.0})"));
  ASSERT_TRUE(r.thermal_known);
  EXPECT_NEAR(r.thermal_load[0], 0.9 * std::exp(-1.0 / 41.6), 1e-6);
  // A crash gives no stop record: unknown, the configured initial load applies.
  EXPECT_FALSE(restore(line("transition", "DISARMED")).thermal_known);
}
