// The real talus-bridge --backend replay publishing a recorded trial on DDS; this test is the
// controller and compares every published sample with the recording.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "child_process.hpp"
#include "replay_support.hpp"
#include "talus/bridge/replay_backend.hpp"
#include "talus/bus.hpp"
#include "talus/clock.hpp"

using namespace talus;
using namespace talus::testing;
using namespace std::chrono_literals;

namespace {

class ReplayProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = unique_domain_id();
    dir_ = "/tmp/talus-replay-process-" + std::to_string(getpid()) + "-" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(dir_);
    std::filesystem::copy(std::string(TALUS_SOURCE_DIR) + "/config", dir_, std::filesystem::copy_options::recursive);
    trial_ = recorded_trial(400);
    write_csv(dir_ + "/trial.csv", trial_);
    env_ = test_env(domain_);
    for (const auto& [k, v] : env_) setenv(k.c_str(), v.c_str(), 1);
    sys_ = load_system_config(std::string(TALUS_SOURCE_DIR) + "/config/talus.yaml");
    participant_ = std::make_unique<bus::Participant>(sys_, "replay-test");
    samples_ = participant_->reader(topics::sensor_sample(msg::DEVICE_LEFT));
    commands_ = participant_->writer(topics::actuator_command(msg::DEVICE_LEFT));
  }
  void TearDown() override {
    if (bridge_ && bridge_->running()) bridge_->stop();
    std::filesystem::remove_all(dir_);
  }

  void start_bridge(const std::vector<std::pair<std::string, std::string>>& edits, std::vector<std::string> flags) {
    std::ifstream in(std::string(TALUS_SOURCE_DIR) + "/config/bridge.yaml");  // edits start from the shipped file
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto replace = [&](const std::string& a, const std::string& b) {
      const auto pos = text.find(a);
      ASSERT_NE(pos, std::string::npos) << a;
      text.replace(pos, a.size(), b);
    };
    replace("backend: simulated", "backend: replay");
    replace("\n  file: \"\"", "\n  file: trial.csv");  // relative to bridge.yaml's folder
    replace("assume_armed_for_tests: false", "assume_armed_for_tests: true");
    for (const auto& [a, b] : edits) replace(a, b);
    std::ofstream(dir_ + "/bridge.yaml") << text;
    std::vector<std::string> argv{bin("talus-bridge"), "--config", dir_ + "/bridge.yaml", "--log-level", "info"};
    argv.insert(argv.end(), flags.begin(), flags.end());
    bridge_ = std::make_unique<ChildProcess>(argv, env_);
  }

  // Answers every sample until the bridge exits; returns the samples in arrival order.
  std::vector<msg::SensorSample> control_until_exit() {
    std::vector<msg::SensorSample> got;
    msg::SensorSample s;
    const int64_t give_up = monotonic_ns() + 60'000'000'000;
    while (monotonic_ns() < give_up) {
      const bool running = bridge_->running();
      if (samples_->wait(5ms)) {
        while (samples_->take(s)) {
          last_rx_ns_ = monotonic_ns();
          if (got.empty()) first_rx_ns_ = last_rx_ns_;
          // A lockstep bridge publishes an unanswered sample again (lockstep_resend_ms): the
          // repeat is the same sample, answered again but counted once.
          if (!got.empty() && got.back().sequence_number() == s.sequence_number()) {
            EXPECT_EQ(got.back().hw_time_ns(), s.hw_time_ns()) << "a repeat must be the same sample";
          } else {
            got.push_back(s);
          }
          msg::ActuatorCommand c;
          c.device_id(msg::DEVICE_LEFT);
          c.sequence_number(s.sequence_number());
          c.sample_sequence_number(s.sequence_number());
          c.mode(msg::MODE_TRACKING);
          c.motor_current_a(0.001 * static_cast<double>(s.sequence_number() % 1000));
          commands_->write(c);
        }
      } else if (!running) {
        break;
      }
    }
    return got;
  }

  int domain_ = 0;
  std::string dir_;
  std::vector<msg::SensorSample> trial_;
  std::map<std::string, std::string> env_;
  SystemConfig sys_;
  std::unique_ptr<bus::Participant> participant_;
  std::unique_ptr<bus::Reader<msg::SensorSample>> samples_;
  std::unique_ptr<bus::Writer<msg::ActuatorCommand>> commands_;
  std::unique_ptr<ChildProcess> bridge_;
  int64_t first_rx_ns_ = 0, last_rx_ns_ = 0;
};

}  // namespace

TEST_F(ReplayProcess, LockstepPublishesEveryRecordedSampleInOrderThenEnds) {
  // Lockstep: the bridge waits for each answer, so once this test is matched nothing is lost.
  start_bridge({{"timing: realtime", "timing: lockstep"}}, {});
  const auto got = control_until_exit();
  ASSERT_EQ(bridge_->wait(10'000ms), 0) << bridge_->output();
  const std::string out = bridge_->output();
  ASSERT_FALSE(got.empty()) << out;
  const uint64_t first = got.front().sequence_number();
  std::printf("[ bench    ] lockstep replay: %zu of %zu samples seen (first %llu)\n", got.size(), trial_.size(),
              static_cast<unsigned long long>(first));
  EXPECT_LE(first, 20u) << "lost more than the samples published before DDS discovery";
  EXPECT_EQ(got.size(), trial_.size() - (first - 1)) << "a sample was lost after the test matched";
  uint64_t estop = 0, open = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const auto& s = got[i];
    ASSERT_EQ(s.sequence_number(), first + i) << "out of order";
    ASSERT_TRUE(same_recorded_fields(trial_[s.sequence_number() - 1], s)) << "sample " << s.sequence_number();
    EXPECT_EQ(s.device_id(), msg::DEVICE_LEFT);
    // A sample reports the output of the interval it ends: the one after an e-stop sample.
    if (i > 0 && got[i - 1].hw_estop_active()) {
      ++estop;
      EXPECT_EQ(s.output_gate(), msg::GATE_HARDWARE_ESTOP) << "a recorded e-stop gates the output like a live one";
      EXPECT_EQ(s.applied_current_a(), 0.0);
    } else if (s.output_gate() == msg::GATE_OPEN) {
      ++open;
    }
  }
  EXPECT_EQ(estop, 20u);
  EXPECT_GT(open, 0u) << "the controller's answers were never applied";
  EXPECT_NE(out.find("end of recording"), std::string::npos) << out;
  EXPECT_NE(out.find("replay summary: samples=400 passes=1 commands=400"), std::string::npos) << out;
}

TEST_F(ReplayProcess, RealtimeLoopingReplayKeepsOrderAcrossPasses) {
  start_bridge({{"loop: false", "loop: true"}}, {"--ticks", "1000"});
  const auto got = control_until_exit();
  ASSERT_EQ(bridge_->wait(10'000ms), 0) << bridge_->output();
  ASSERT_GT(got.size(), 1u) << bridge_->output();
  const int64_t pass_ns = trial_.back().hw_time_ns() - trial_.front().hw_time_ns() + 1'000'000;
  std::printf("[ bench    ] realtime looping replay: %zu of 1000 samples seen, %.0f samples/s\n", got.size(),
              (got.size() - 1) * 1e9 / double(last_rx_ns_ - first_rx_ns_));
  uint64_t prev_seq = 0;
  int64_t prev_hw = -1;
  for (const auto& s : got) {
    ASSERT_GT(s.sequence_number(), prev_seq);
    ASSERT_GT(s.hw_time_ns(), prev_hw);
    const std::size_t k = s.sequence_number() - 1;
    const auto pass = static_cast<int64_t>(k / trial_.size());
    ASSERT_TRUE(same_recorded_fields(trial_[k % trial_.size()], s, pass * pass_ns)) << "tick " << s.sequence_number();
    prev_seq = s.sequence_number();
    prev_hw = s.hw_time_ns();
  }
  EXPECT_EQ(got.back().sequence_number(), 1000u);
  EXPECT_NE(bridge_->output().find("replay summary: samples=1000 passes=3"), std::string::npos) << bridge_->output();
}

TEST_F(ReplayProcess, BadRecordingsStopTheBridgeWithFileAndLine) {
  auto run = [&](const std::string& file_value) {
    start_bridge({{"\n  file: trial.csv", "\n  file: " + file_value}}, {});
    const int code = bridge_->wait(20'000ms);
    return std::make_pair(code, bridge_->output());
  };
  std::ofstream(dir_ + "/typo.csv") << "hw_time_ns,heel_pos_m\n0,1\n";
  std::ofstream(dir_ + "/trial.txt") << "hw_time_ns\n0\n";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"nothere.csv", "replay.file: recording '" + dir_ + "/nothere.csv' does not exist"},
      {"\"\"", "replay.file: backend replay needs a recording"},
      {"trial.txt", "format unknown from its extension"},
      {"typo.csv", dir_ + "/typo.csv:1: column 2 'heel_pos_m' is not a SensorSample field"},
  };
  for (const auto& [value, expect] : cases) {
    const auto [code, out] = run(value);
    EXPECT_EQ(code, 2) << value << "\n" << out;
    EXPECT_NE(out.find(expect), std::string::npos) << value << "\n" << out;
  }
}

// The regression workflow itself: talus-record records a live sim-sea bridge, and the bridge
// replays that MCAP file; every replayed sample carries what was recorded.
TEST_F(ReplayProcess, TrialRecordedByTalusRecordReplaysFieldForField) {
  if (!std::filesystem::exists(bin("talus-record"))) {
    GTEST_SKIP() << "this build has no recorder (recorder/ left out)";
  }
  const std::string mcap = dir_ + "/live.mcap";
  ChildProcess recorder({bin("talus-record"), "--config-dir", dir_, "-o", mcap}, env_);
  const int64_t give_up = monotonic_ns() + 20'000'000'000;
  while (recorder.output().find("recording to") == std::string::npos && monotonic_ns() < give_up) {
    ASSERT_TRUE(recorder.running()) << recorder.output();
    std::this_thread::sleep_for(20ms);
  }
  std::this_thread::sleep_for(500ms);  // the recorder's readers match the bridge's writers
  // 2.5 s of live samples: on a loaded CI host discovery alone has taken longer than 0.8 s.
  ChildProcess live({bin("talus-bridge"), "--config-dir", dir_, "--backend", "sim-sea", "--ticks", "2500"}, env_);
  ASSERT_EQ(live.wait(60'000ms), 0) << live.output();
  std::this_thread::sleep_for(300ms);
  ASSERT_EQ(recorder.stop(), 0) << recorder.output();
  const auto recorded =
      bridge::replay::read_samples(*bridge::replay::open(mcap, topics::sensor_sample(msg::DEVICE_LEFT).name));
  ASSERT_GT(recorded.size(), 100u) << recorder.output();

  msg::SensorSample stale;
  while (samples_->take(stale)) {
  }  // the live bridge's last sample is still in this test's reader
  start_bridge({{"\n  file: trial.csv", "\n  file: live.mcap"}, {"timing: realtime", "timing: lockstep"}}, {});
  const auto got = control_until_exit();
  ASSERT_EQ(bridge_->wait(10'000ms), 0) << bridge_->output();
  ASSERT_FALSE(got.empty()) << bridge_->output();
  const uint64_t first = got.front().sequence_number();
  std::printf("[ bench    ] talus-record -> replay: %zu samples recorded of 2500, %zu replayed samples seen\n",
              recorded.size(), got.size());
  EXPECT_EQ(got.size(), recorded.size() - (first - 1));
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].sequence_number(), first + i);
    ASSERT_TRUE(same_recorded_fields(recorded[got[i].sequence_number() - 1], got[i])) << got[i].sequence_number();
  }
  EXPECT_TRUE(got.back().truth().present()) << "a simulated trial keeps its ground truth";
  EXPECT_NE(bridge_->output().find("end of recording"), std::string::npos);
}
