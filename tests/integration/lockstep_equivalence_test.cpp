// A distributed run in lockstep (talus-bridge and talus-controller as separate processes over
// real DDS) integrates the same trajectory as talus-sim --rig, the same software ticked in one
// process without DDS, for the same configuration: to 1e-9 m (heel) and 1e-9 rad / 1e-9 N
// (the cable device's ankle and tension) at every observed sample, for each law and rig.
// What this pins: every sample is answered by the command computed from that very sample,
// nothing is lost or reordered between the processes, CDR round-trips doubles exactly, and
// the bridge's gate and hold add nothing the offline run does not have.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "child_process.hpp"
#include "talus/bus.hpp"
#include "talus/mcap/contracts.hpp"
#include "talus/mcap/reader.hpp"
#include "talus/wire.hpp"
#include "test_config.hpp"

using namespace std::chrono_literals;
using namespace talus;
using namespace talus::testing;
namespace fs = std::filesystem;

namespace {

constexpr uint64_t kTicks = 4000;  // four 1 s strides at 1 kHz

struct Observed {
  double heel_truth_m = 0.0;
  double ankle_truth_rad = 0.0;  // the cable device's plant state (0 on the series-elastic one)
  double tension_truth_n = 0.0;
  double applied_current_a = 0.0;
  msg::OutputGate gate = msg::GATE_NO_COMMAND;
};

Observed observed(const msg::SensorSample& s) {
  return {s.truth().heel_position_m(), s.truth().ankle_angle_rad(), s.truth().cable_tension_n(), s.applied_current_a(),
          s.output_gate()};
}

// One run: the law the controller is told to run and the rig profile (config/rigs/) of both sides.
struct Case {
  std::string name;
  std::string law;
  std::string rig;  // "" = talus.yaml's own devices (the series-elastic orthosis)
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class LockstepEquivalence : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("talus-lockstep-" + std::to_string(::getpid()) + "-" + GetParam().name);
    ASSERT_NO_FATAL_FAILURE(copy_config(dir_.string()));
    // The shipped configuration (realistic plant, the demo's disturbance, FSR reference), with
    // no supervisor: the bridge's test-only armed stand-in and a controller that does not wait
    // for ARMED. Everything else as shipped.
    ASSERT_NO_FATAL_FAILURE(lockstep_without_supervisor(dir_.string()));
    domain_ = unique_domain_id();
    env_ = test_env(domain_);
    if (!GetParam().rig.empty()) env_["TALUS_RIG"] = GetParam().rig;
    for (const auto& [k, v] : env_) setenv(k.c_str(), v.c_str(), 1);
  }
  void TearDown() override {
    fs::remove_all(dir_);
    unsetenv("TALUS_RIG");
  }

  std::map<uint64_t, Observed> offline() {
    const std::string mcap = (dir_ / "offline.mcap").string();
    ChildProcess sim({bin("talus-sim"), "--rig", "--config-dir", dir_.string(), "--law", GetParam().law, "--ticks",
                      std::to_string(kTicks), "--mcap", mcap, "--quiet"},
                     env_);
    const int rc = sim.wait(120'000ms);
    EXPECT_EQ(rc, 0) << sim.output();
    std::map<uint64_t, Observed> out;
    if (rc != 0) return out;
    mcap::McapReader reader(mcap);
    auto cursor = reader.messages({topics::sensor_sample(msg::DEVICE_LEFT).name});
    mcap::MessageView m;
    msg::SensorSample s;
    while (cursor.next(m)) {
      talus::wire::decode(m, s);
      out[s.sequence_number()] = observed(s);
    }
    return out;
  }

  fs::path dir_;
  int domain_ = 0;
  std::map<std::string, std::string> env_;
};

TEST_P(LockstepEquivalence, DistributedRunMatchesTalusSimToOneNanometre) {
  const auto expected = offline();
  ASSERT_EQ(expected.size(), kTicks);

  // This test listens with the recorder's reader profile (deep history): it sees the samples,
  // it takes no part in the lockstep.
  const SystemConfig sys = load_system_config((dir_ / "talus.yaml").string());
  bus::Participant participant(sys, "lockstep-equivalence-test");
  auto samples = participant.reader(topics::sensor_sample(msg::DEVICE_LEFT), bus::ReaderRole::Record);

  // The bridge first: in lockstep it waits for the controller before its first tick, so once
  // this test's reader is matched too, the controller starts the run.
  ChildProcess bridge({bin("talus-bridge"), "--config-dir", dir_.string(), "--ticks", std::to_string(kTicks)}, env_);
  const auto match_deadline = std::chrono::steady_clock::now() + 30s;
  while (samples->status().matched == 0 && std::chrono::steady_clock::now() < match_deadline)
    std::this_thread::sleep_for(10ms);
  ASSERT_GT(samples->status().matched, 0) << bridge.output();
  std::this_thread::sleep_for(100ms);  // the bridge's side of the match
  ChildProcess controller({bin("talus-controller"), "--config-dir", dir_.string(), "--law", GetParam().law}, env_);

  std::map<uint64_t, Observed> got;
  msg::SensorSample s;
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  while (std::chrono::steady_clock::now() < deadline) {
    if (samples->wait(50ms)) {
      while (samples->take(s)) got[s.sequence_number()] = observed(s);
    }
    if (!bridge.running()) break;
  }
  while (samples->take(s)) got[s.sequence_number()] = observed(s);
  ASSERT_EQ(bridge.wait(10'000ms), 0) << bridge.output();
  EXPECT_EQ(controller.stop(), 0) << controller.output();
  const std::string bridge_log = bridge.output();
  EXPECT_EQ(bridge_log.find("ticks advanced after the"), std::string::npos) << "a tick went ahead without its answer:\n"
                                                                            << bridge_log;

  // Every sample this test saw (best-effort to the test; the lockstep itself loses nothing).
  ASSERT_GE(got.size(), kTicks * 9 / 10) << "too few samples observed to compare";
  ASSERT_GE(got.rbegin()->first, kTicks - kTicks / 100) << "the end of the run was not observed";
  double max_heel = 0.0, max_ankle = 0.0, max_tension = 0.0, motion = 0.0;
  uint64_t compared = 0, open = 0;
  for (const auto& [seq, o] : got) {
    ASSERT_TRUE(expected.count(seq)) << "sample " << seq << " beyond the offline run";
    const auto& e = expected.at(seq);
    max_heel = std::max(max_heel, std::abs(o.heel_truth_m - e.heel_truth_m));
    max_ankle = std::max(max_ankle, std::abs(o.ankle_truth_rad - e.ankle_truth_rad));
    max_tension = std::max(max_tension, std::abs(o.tension_truth_n - e.tension_truth_n));
    motion = std::max({motion, std::abs(e.heel_truth_m), std::abs(e.ankle_truth_rad)});
    ASSERT_LE(max_heel, 1e-9) << "heel trajectories part at sample " << seq << ": " << o.heel_truth_m << " vs "
                              << e.heel_truth_m;
    ASSERT_LE(max_ankle, 1e-9) << "ankle angles part at sample " << seq;
    ASSERT_LE(max_tension, 1e-9) << "cable tensions part at sample " << seq;
    ASSERT_EQ(o.applied_current_a, e.applied_current_a) << "applied current at sample " << seq;
    ASSERT_EQ(o.gate, e.gate) << "gate at sample " << seq;
    open += o.gate == msg::GATE_OPEN;
    ++compared;
  }
  EXPECT_GT(open, compared * 9 / 10) << "the law was not driving the plant";
  EXPECT_GT(motion, 1e-3) << "the plant did not move: the comparison would prove nothing";
  std::printf(
      "[ measured ] %s: %llu of %llu samples compared, max |difference| heel %.3g m, ankle %.3g rad, "
      "tension %.3g N; gate open in %llu\n",
      GetParam().name.c_str(), static_cast<unsigned long long>(compared), static_cast<unsigned long long>(kTicks),
      max_heel, max_ankle, max_tension, static_cast<unsigned long long>(open));
}

// The controller's half of the lockstep resend: a sample published again is answered with the
// same command, the law is not stepped twice (one ControllerState per sample), and a repeat
// after motion was withdrawn carries zero current. The test plays bridge and supervisor.
TEST(LockstepRepeat, RepeatedSampleGetsTheSameAnswerAndZeroOnceDisarmed) {
  const int domain = unique_domain_id();
  auto env = test_env(domain);
  for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
  const std::string cfg = std::string(TALUS_SOURCE_DIR) + "/config";
  const SystemConfig sys = load_system_config(cfg + "/talus.yaml");
  bus::Participant participant(sys, "lockstep-repeat-test");
  auto samples = participant.writer(topics::sensor_sample(msg::DEVICE_LEFT));
  auto status = participant.writer(topics::safety_status());
  auto commands = participant.reader(topics::actuator_command(msg::DEVICE_LEFT), bus::ReaderRole::Record);
  auto states = participant.reader(topics::controller_state(msg::DEVICE_LEFT), bus::ReaderRole::Record);
  ChildProcess controller({bin("talus-controller"), "--config-dir", cfg},
                          env);  // shipped config: follows the supervisor

  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while ((samples->status().matched == 0 || commands->status().matched == 0 || status->status().matched == 0) &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_GT(commands->status().matched, 0) << controller.output();
  msg::SafetyStatus st;
  st.state(msg::SAFETY_STATE_ARMED);
  status->write(st);
  std::this_thread::sleep_for(300ms);  // the controller polls the status at least every 100 ms

  msg::SensorSample s;
  s.device_id(msg::DEVICE_LEFT);
  s.device_kind(msg::DEVICE_KIND_SERIES_ELASTIC);
  s.sequence_number(1);
  s.hw_time_ns(1'000'000);
  s.heel_position_m(-0.005);
  s.transmission_position_m(-0.005);
  std::vector<msg::ActuatorCommand> got;
  auto publish_until_answered = [&](std::size_t want) {
    msg::ActuatorCommand c;
    for (int i = 0; i < 60 && got.size() < want; ++i) {
      samples->write(s);
      if (commands->wait(50ms)) {
        while (commands->take(c)) got.push_back(c);
      }
    }
    return got.size() >= want;
  };
  ASSERT_TRUE(publish_until_answered(1)) << controller.output();
  ASSERT_TRUE(publish_until_answered(got.size() + 1)) << "no answer to the repeat\n" << controller.output();
  for (const auto& c : got) {
    EXPECT_EQ(c.sample_sequence_number(), 1u);
    EXPECT_EQ(c.sequence_number(), got.front().sequence_number()) << "a repeat is the same command";
    EXPECT_EQ(c.motor_current_a(), got.front().motor_current_a());
    EXPECT_EQ(c.mode(), msg::MODE_TRACKING);
  }
  ASSERT_NE(got.front().motor_current_a(), 0.0)
      << "the armed answer must drive, or the zero check below proves nothing";

  st.state(msg::SAFETY_STATE_DISARMED);
  status->write(st);
  std::this_thread::sleep_for(300ms);
  const std::size_t before = got.size();
  ASSERT_TRUE(publish_until_answered(before + 1)) << controller.output();
  for (std::size_t i = before; i < got.size(); ++i) {
    EXPECT_EQ(got[i].motor_current_a(), 0.0) << "a repeat after disarming carries zero";
    EXPECT_EQ(got[i].mode(), msg::MODE_ZERO_OUTPUT);
  }

  std::this_thread::sleep_for(200ms);
  msg::ControllerState state;
  int states_for_1 = 0;
  while (states->take(state)) states_for_1 += state.sample_sequence_number() == 1;
  EXPECT_EQ(states_for_1, 1) << "the law stepped more than once on one sample";
  EXPECT_EQ(controller.stop(), 0) << controller.output();
}

INSTANTIATE_TEST_SUITE_P(Laws, LockstepEquivalence,
                         ::testing::Values(Case{"adaptive", "adaptive", ""}, Case{"pid", "pid", ""},
                                           Case{"cable", "switched-cable", "cable"}),
                         [](const auto& info) { return info.param.name; });

}  // namespace
