// The real talus-bridge process: watchdog, dead-man, rejection, clamping and hardware e-stop,
// driven over DDS by this test acting as supervisor and controller.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "child_process.hpp"
#include "talus/bus.hpp"
#include "talus/clock.hpp"

using namespace talus;
using namespace talus::testing;
using namespace std::chrono_literals;

namespace {

class BridgeProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = unique_domain_id();
    estop_file_ = "/tmp/talus-estop-" + std::to_string(getpid());
    ::unlink(estop_file_.c_str());
    // A private copy of config/ (plant files resolve relative to the bridge config).
    cfg_dir_ = "/tmp/talus-bridge-test-" + std::to_string(getpid());
    std::filesystem::remove_all(cfg_dir_);
    std::filesystem::copy(std::string(TALUS_SOURCE_DIR) + "/config", cfg_dir_,
                          std::filesystem::copy_options::recursive);
    cfg_file_ = cfg_dir_ + "/bridge.yaml";
    std::ifstream in(std::string(TALUS_SOURCE_DIR) + "/config/bridge.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto replace = [&](const std::string& a, const std::string& b) {
      const auto pos = text.find(a);
      ASSERT_NE(pos, std::string::npos) << a;
      text.replace(pos, a.size(), b);
    };
    replace("hardware_estop_file: \"\"", "hardware_estop_file: \"" + estop_file_ + "\"");
    replace("preset: realistic", "preset: thesis");
    std::ofstream(cfg_file_) << text;

    const auto env = test_env(domain_);
    for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
    sys_ = load_system_config(std::string(TALUS_SOURCE_DIR) + "/config/talus.yaml");
    participant_ = std::make_unique<bus::Participant>(sys_, "bridge-test");
    samples_ = participant_->reader(topics::sensor_sample(msg::DEVICE_LEFT));
    commands_ = participant_->writer(topics::actuator_command(msg::DEVICE_LEFT));
    status_ = participant_->writer(topics::safety_status());
    bridge_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{bin("talus-bridge"), "--config", cfg_file_, "--log-level", "info"}, env);
  }

  void TearDown() override {
    if (bridge_) {
      EXPECT_EQ(bridge_->stop(), 0) << bridge_->output();
    }
    ::unlink(estop_file_.c_str());
    std::filesystem::remove_all(cfg_dir_);
  }

  // Runs for up to `d`, answering every sample with `current(seq)` and publishing an ARMED
  // status at 100 Hz while `armed()`; stops early once `until(sample)` holds (the machine may
  // be slow: tests wait for the expected state with a generous bound instead of a fixed time).
  // Returns the last sample seen.
  msg::SensorSample drive(std::chrono::milliseconds d, const std::function<double(uint64_t)>& current,
                          const std::function<bool()>& armed, bool answer = true,
                          const std::function<bool(const msg::SensorSample&)>& until = {}) {
    msg::SensorSample s, last;
    const int64_t end = monotonic_ns() + d.count() * 1'000'000;
    int64_t next_status = 0;
    while (monotonic_ns() < end) {
      if (armed() && monotonic_ns() >= next_status) {
        msg::SafetyStatus st;
        st.state(msg::SAFETY_STATE_ARMED);
        st.motion_permitted(true);
        status_->write(st);
        next_status = monotonic_ns() + 10'000'000;
      }
      if (!samples_->wait(5ms)) continue;
      while (samples_->take(s)) {
        last = s;
        ++received_;
        if (until && until(s)) return last;
        if (!answer) continue;
        msg::ActuatorCommand c;
        c.device_id(msg::DEVICE_LEFT);
        c.sequence_number(s.sequence_number());
        c.sample_sequence_number(s.sequence_number());
        c.mode(msg::MODE_TRACKING);
        c.motor_current_a(current(s.sequence_number()));
        commands_->write(c);
      }
    }
    return last;
  }

  int domain_ = 0;
  std::string estop_file_, cfg_dir_, cfg_file_;
  SystemConfig sys_;
  std::unique_ptr<bus::Participant> participant_;
  std::unique_ptr<bus::Reader<msg::SensorSample>> samples_;
  std::unique_ptr<bus::Writer<msg::ActuatorCommand>> commands_;
  std::unique_ptr<bus::Writer<msg::SafetyStatus>> status_;
  std::unique_ptr<ChildProcess> bridge_;
  uint64_t received_ = 0;
};

auto always = [] { return true; };
auto never = [] { return false; };
auto amps = [](double a) { return [a](uint64_t) { return a; }; };

}  // namespace

// The rate itself is measured by bench/, not asserted here (shared, noisy machines).
TEST_F(BridgeProcess, PublishesContinuouslyAndStaysZeroWithoutSupervisor) {
  const auto s = drive(10s, amps(1.0), never, true, [this](const msg::SensorSample&) { return received_ >= 500; });
  EXPECT_GE(received_, 500u) << bridge_->output();
  EXPECT_EQ(s.applied_current_a(), 0.0);
  EXPECT_EQ(s.output_gate(), msg::GATE_SUPERVISOR_STALE);
  EXPECT_EQ(s.counters().commands_applied(), 0u);
}

auto gate_is = [](msg::OutputGate g, uint32_t min_count = 0) {
  return [g, min_count](const msg::SensorSample& s) {
    return s.output_gate() == g &&
           s.counters().commands_applied() + s.counters().commands_rejected() + s.counters().watchdog_zeroed_ticks() >=
               min_count;
  };
};

TEST_F(BridgeProcess, AppliesCommandsOnlyWhileArmedAndFresh) {
  auto s = drive(10s, amps(1.5), always, true, [](const msg::SensorSample& x) {
    return x.output_gate() == msg::GATE_OPEN && x.counters().commands_applied() > 100;
  });
  EXPECT_EQ(s.output_gate(), msg::GATE_OPEN) << bridge_->output();
  EXPECT_DOUBLE_EQ(s.applied_current_a(), 1.5);
  EXPECT_GT(s.counters().commands_applied(), 100u);

  // Dead-man: the "supervisor" stops publishing; output must drop (50 ms timeout).
  s = drive(10s, amps(1.5), never, true, gate_is(msg::GATE_SUPERVISOR_STALE));
  EXPECT_EQ(s.output_gate(), msg::GATE_SUPERVISOR_STALE);
  EXPECT_EQ(s.applied_current_a(), 0.0);
}

TEST_F(BridgeProcess, WatchdogZeroesWhenControllerStops) {
  drive(10s, amps(1.0), always, true, gate_is(msg::GATE_OPEN, 50));
  const auto s = drive(10s, amps(1.0), always, /*answer=*/false, [](const msg::SensorSample& x) {
    return x.output_gate() == msg::GATE_COMMAND_STALE && x.counters().watchdog_zeroed_ticks() > 100;
  });
  EXPECT_EQ(s.output_gate(), msg::GATE_COMMAND_STALE) << bridge_->output();
  EXPECT_EQ(s.applied_current_a(), 0.0);
  EXPECT_GT(s.counters().watchdog_zeroed_ticks(), 100u);
}

TEST_F(BridgeProcess, RejectsNonFiniteAndClampsOverLimit) {
  auto s = drive(10s, amps(std::nan("")), always, true, [](const msg::SensorSample& x) {
    return x.output_gate() == msg::GATE_COMMAND_REJECTED && x.counters().commands_rejected() > 100;
  });
  EXPECT_EQ(s.output_gate(), msg::GATE_COMMAND_REJECTED) << bridge_->output();
  EXPECT_EQ(s.applied_current_a(), 0.0);
  EXPECT_GT(s.counters().commands_rejected(), 100u);

  // Above the 5 A hardware limit, below 15 A plausibility.
  s = drive(10s, amps(8.0), always, true, [](const msg::SensorSample& x) {
    return x.output_gate() == msg::GATE_OPEN && x.counters().commands_clamped() > 100;
  });
  EXPECT_EQ(s.output_gate(), msg::GATE_OPEN);
  EXPECT_DOUBLE_EQ(s.applied_current_a(), 5.0);
  EXPECT_TRUE(s.applied_current_clamped());
  EXPECT_GT(s.counters().commands_clamped(), 100u);
}

TEST_F(BridgeProcess, HardwareEstopInputForcesZero) {
  drive(10s, amps(1.0), always, true, gate_is(msg::GATE_OPEN, 50));
  std::ofstream(estop_file_) << "pressed";
  const auto s = drive(10s, amps(1.0), always, true, gate_is(msg::GATE_HARDWARE_ESTOP));
  EXPECT_TRUE(s.hw_estop_active());
  EXPECT_EQ(s.output_gate(), msg::GATE_HARDWARE_ESTOP) << bridge_->output();
  EXPECT_EQ(s.applied_current_a(), 0.0);
}
