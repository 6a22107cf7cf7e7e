// The operator's trial session with real processes: talus-launch (the demo manifest: recorder,
// supervisor, bridge on sim-sea, controller) keeps everything running through e-stops; reset
// and re-arm continue the same trial and the same recording. And a trip latched by an earlier
// run is shown and can be reset instead of ending the launch. Timing is never asserted: waits
// have generous bounds for a loaded CI host; the tick-rate part of the health verdict is a
// timing property, so it is reported here, not asserted.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include "child_process.hpp"
#include "talus/bus.hpp"
#include "talus/clock.hpp"
#include "talus/mcap/contracts.hpp"
#include "talus/mcap/reader.hpp"
#include "talus/topics.hpp"
#include "test_config.hpp"

using namespace talus;
using namespace talus::testing;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

class OperatorSession : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = "/tmp/talus-session-test-" + std::to_string(getpid()) + "-" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    // A cold winding model (the shipped fail-safe start needs ~9 s of cooling before the first
    // arm, which is the supervisor's business, not this test's), the demo's dashboard on any
    // free port (tests beside this one run dashboards too).
    ASSERT_NO_FATAL_FAILURE(make_test_config(dir_, /*wide=*/false));
    env_ = test_env(unique_domain_id());
    env_["TALUS_CONFIG_DIR"] = dir_ + "/config";
    for (const auto& [k, v] : env_) setenv(k.c_str(), v.c_str(), 1);
    sys_ = load_system_config(std::string(TALUS_SOURCE_DIR) + "/config/talus.yaml");
    participant_ = std::make_unique<bus::Participant>(sys_, "session-test");
    samples_ = participant_->reader(topics::sensor_sample(msg::DEVICE_LEFT));
    status_ = participant_->reader(topics::safety_status());
  }
  void TearDown() override {
    if (HasFailure() && launch_) std::cerr << "---- talus-launch\n" << launch_->output().substr(0, 8000) << "\n";
    launch_.reset();
    fs::remove_all(dir_);
  }

  void start_launch(double seconds) {
    launch_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{bin("talus-launch"), "demo", "--duration", std::to_string(seconds), "--trials-dir",
                                 dir_ + "/trials"},
        env_);
  }

  int cli(const std::string& tool, const std::string& reason = "session test") {
    ChildProcess p({bin("talus-" + tool), "--operator", "tester", "--reason", reason, "--timeout", "15"}, env_);
    const int rc = p.wait(30s);
    if (rc != 0) std::cerr << tool << ": " << p.output();
    return rc;
  }

  // Pre-arm may refuse for a while (fresh data after a reset, the ankle inside its warning band
  // in swing): ask again as an operator would, for up to 30 s.
  // Gives up at once when the launcher has ended (nothing left to answer), and reports why.
  int until_accepted(const std::string& tool) {
    int rc = 1;
    const auto end = std::chrono::steady_clock::now() + 60s;
    while (rc != 0 && std::chrono::steady_clock::now() < end) {
      if (launch_ && !launch_->running()) {
        ADD_FAILURE() << tool << ": talus-launch ended (exit " << launch_->exit_code() << ")\n" << launch_->output();
        return rc;
      }
      rc = cli(tool);
      if (rc != 0) std::this_thread::sleep_for(500ms);
    }
    return rc;
  }
  int arm() { return until_accepted("arm"); }
  int reset() { return until_accepted("reset"); }

  // Polls the live topics until `pred` holds or `timeout` passes.
  bool wait_for(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      samples_->wait(10ms);
      while (samples_->take(sample_)) {
      }
      while (status_->take(st_)) have_status_ = true;
      if (pred()) return true;
    }
    return false;
  }
  bool state_is(msg::SafetyState s) { return have_status_ && st_.state() == s; }
  bool driving() {
    return state_is(msg::SAFETY_STATE_ARMED) && sample_.output_gate() == msg::GATE_OPEN &&
           sample_.applied_current_a() != 0.0;
  }

  std::string dir_;
  std::map<std::string, std::string> env_;
  SystemConfig sys_;
  std::unique_ptr<bus::Participant> participant_;
  std::unique_ptr<bus::Reader<msg::SensorSample>> samples_;
  std::unique_ptr<bus::Reader<msg::SafetyStatus>> status_;
  msg::SensorSample sample_;
  msg::SafetyStatus st_;
  bool have_status_ = false;
  std::unique_ptr<ChildProcess> launch_;
};

std::string recording_in(const std::string& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.path().extension() == ".mcap") return e.path().string();
  }
  return "";
}

}  // namespace

TEST_F(OperatorSession, ThreeEstopsResetAndRearmInOneLaunchAndOneRecording) {
  start_launch(90);
  ASSERT_TRUE(wait_for([&] { return driving(); }, 60s)) << "the demo never armed and drove";
  for (int round = 1; round <= 3; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    ASSERT_EQ(cli("estop", "round " + std::to_string(round)), 0);
    ASSERT_TRUE(
        wait_for([&] { return state_is(msg::SAFETY_STATE_ESTOPPED) && sample_.applied_current_a() == 0.0; }, 10s))
        << "e-stop did not zero the output";
    std::this_thread::sleep_for(500ms);
    ASSERT_TRUE(launch_->running()) << "the launcher ended the session on an e-stop";
    ASSERT_TRUE(
        wait_for([&] { return state_is(msg::SAFETY_STATE_ESTOPPED) && sample_.applied_current_a() == 0.0; }, 2s))
        << "output must stay zero while e-stopped";
    ASSERT_EQ(reset(), 0);
    ASSERT_TRUE(wait_for([&] { return state_is(msg::SAFETY_STATE_DISARMED); }, 10s));
    ASSERT_EQ(arm(), 0);
    ASSERT_TRUE(wait_for([&] { return driving(); }, 10s)) << "tracking did not resume after the re-arm";
  }
  launch_->signal(SIGINT);
  const int rc = launch_->wait(60s);
  const std::string out = launch_->output();
  EXPECT_NE(out.find("interruptions     3"), std::string::npos) << out;
  std::size_t listed = 0;
  for (std::size_t p = 0; (p = out.find("(operator e-stop: not a failure)", p)) != std::string::npos; ++p) ++listed;
  EXPECT_EQ(listed, 3u) << out;
  EXPECT_EQ(out.find("problem           safety:"), std::string::npos) << "an operator e-stop is not a failure\n" << out;
  // Only the tick rate (a timing property of this shared host) may keep the verdict from healthy.
  std::istringstream lines(out);
  for (std::string l; std::getline(lines, l);) {
    if (l.rfind("  problem", 0) == 0 && l.find("tick rate") == std::string::npos) ADD_FAILURE() << l;
    if (l.rfind("  problem", 0) == 0) std::cout << "note (timing, not asserted):" << l.substr(9) << "\n";
  }
  EXPECT_TRUE(rc == 0 || out.find("tick rate") != std::string::npos) << "exit " << rc << "\n" << out;

  // One recording holds all of it, the interruptions marked.
  const std::string file = recording_in(dir_ + "/trials");
  ASSERT_FALSE(file.empty());
  mcap::McapReader r(file);
  int stops = 0, resumes = 0;
  for (const auto& m : r.metadata()) {
    if (m.name == "trial_interruption") {
      ++stops;
      EXPECT_EQ(m.metadata.at("to_state"), "ESTOPPED");
    }
    if (m.name == "trial_resumed") ++resumes;
    if (m.name == "trial_end") {
      EXPECT_EQ(m.metadata.at("interruptions"), "3");
      // The same loop numbers as the launcher's summary.
      for (const char* k : {"ticks", "ticks_per_s", "missed_deadlines", "missing_by_sequence", "answers_late"}) {
        EXPECT_EQ(m.metadata.count(topics::sensor_sample(msg::DEVICE_LEFT).name + "." + k), 1u) << k;
      }
      // The tracking figures in the device's terms (the series-elastic heel error in mm).
      for (const char* k : {"heel_error_mm.rms", "heel_error_mm.max", "heel_error_mm.samples", "strides"}) {
        EXPECT_EQ(m.metadata.count(std::string("talus/left/controller_state.") + k), 1u) << k;
      }
      EXPECT_EQ(m.metadata.count("talus/left/controller_state.ankle_error_perturbation_deg.rms"), 0u);
    }
  }
  EXPECT_EQ(stops, 3);
  EXPECT_EQ(resumes, 3) << "re-armed after each of the three resets";
}

TEST_F(OperatorSession, ATripLatchedByAnEarlierRunIsShownAndCanBeReset) {
  // An earlier run: the supervisor alone, e-stopped, stopped while latched.
  {
    ChildProcess sup({bin("talus-supervisor")}, env_);
    ASSERT_TRUE(wait_for([&] { return state_is(msg::SAFETY_STATE_DISARMED); }, 20s));
    ASSERT_EQ(cli("estop", "earlier run"), 0);
    ASSERT_TRUE(wait_for([&] { return state_is(msg::SAFETY_STATE_ESTOPPED); }, 10s));
    sup.signal(SIGINT);
    ASSERT_EQ(sup.wait(20s), 0) << sup.output();
  }
  have_status_ = false;
  start_launch(90);
  ASSERT_TRUE(wait_for([&] { return state_is(msg::SAFETY_STATE_ESTOPPED); }, 60s)) << "the latch is restored";
  std::this_thread::sleep_for(1s);
  ASSERT_TRUE(launch_->running()) << "the launch must stay up and let the operator reset";
  ASSERT_TRUE(wait_for([&] { return sample_.sequence_number() > 0 && sample_.applied_current_a() == 0.0; }, 20s));
  ASSERT_EQ(reset(), 0);
  ASSERT_EQ(arm(), 0);
  ASSERT_TRUE(wait_for([&] { return driving(); }, 10s));
  launch_->signal(SIGINT);
  launch_->wait(60s);
  const std::string out = launch_->output();
  EXPECT_NE(out.find("from an earlier run"), std::string::npos) << out;
  EXPECT_EQ(out.find("problem           safety:"), std::string::npos) << out;
}

// Processes never outlive their launcher: kill -9 of talus-launch stops every process it
// started (each gets SIGTERM from the kernel, PR_SET_PDEATHSIG, and stops cleanly: the bridge
// zeroes its output first).
TEST_F(OperatorSession, AKilledLauncherLeavesNoProcessBehind) {
  start_launch(90);
  ASSERT_TRUE(wait_for([&] { return driving(); }, 60s)) << "the demo never armed and drove";
  std::vector<pid_t> children;
  std::istringstream lines(launch_->output());
  for (std::string l; std::getline(lines, l);) {
    const auto p = l.find("(pid ");
    if (l.find("talus-launch: started") != std::string::npos && p != std::string::npos) {
      children.push_back(static_cast<pid_t>(std::stol(l.substr(p + 5))));
    }
  }
  ASSERT_GE(children.size(), 4u) << launch_->output();
  launch_->signal(SIGKILL);
  ASSERT_EQ(launch_->wait(10s), 128 + SIGKILL);
  auto alive = [&] {
    int n = 0;
    for (pid_t p : children)
      n += ::kill(p, 0) == 0 && fs::exists("/proc/" + std::to_string(p)) && [&] {
        std::ifstream st("/proc/" + std::to_string(p) + "/stat");
        std::string s;
        std::getline(st, s);
        const auto r = s.rfind(')');
        return r != std::string::npos && s.size() > r + 2 && s[r + 2] != 'Z';
      }();
    return n;
  };
  const auto end = std::chrono::steady_clock::now() + 20s;
  while (alive() > 0 && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(100ms);
  EXPECT_EQ(alive(), 0) << "processes outlived their killed launcher";
  while (samples_->take(sample_)) {
  }
  std::this_thread::sleep_for(500ms);
  EXPECT_FALSE(samples_->take(sample_)) << "a bridge still publishes";
}

TEST_F(OperatorSession, ConfigDirReachesEveryProcess) {
  // `talus-launch --config-dir D` without TALUS_CONFIG_DIR: the processes it starts read D too. The
  // bridge's simulated stride period is changed in D only (1.0 s in the source tree's bridge.yaml), and
  // every SensorSample carries the period the bridge's world walks.
  const std::string cfg = dir_ + "/config/bridge.yaml";
  std::ifstream in(cfg);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string key = "\n    period_s: ";  // sim_sea.strides.period_s
  const auto at = s.find(key);
  ASSERT_NE(at, std::string::npos) << "sim_sea.strides.period_s not found in " << cfg;
  const auto end = s.find(' ', at + key.size());
  ASSERT_NE(end, std::string::npos);
  ASSERT_NE(s.substr(at + key.size(), end - at - key.size()), "1.25") << "pick another period for this test";
  s.replace(at + key.size(), end - at - key.size(), "1.25");
  std::ofstream(cfg) << s;
  env_.erase("TALUS_CONFIG_DIR");
  unsetenv("TALUS_CONFIG_DIR");
  launch_ = std::make_unique<ChildProcess>(
      std::vector<std::string>{bin("talus-launch"), "demo", "--config-dir", dir_ + "/config", "--duration", "8",
                               "--no-record", "--trials-dir", dir_ + "/trials"},
      env_);
  ASSERT_TRUE(wait_for([&] { return sample_.truth().stride_period_s() > 0.0; }, 60s)) << "no SensorSample";
  EXPECT_DOUBLE_EQ(sample_.truth().stride_period_s(), 1.25) << "the bridge did not read " << cfg;
}
