// talus-udp-emulator (an FPGA-like device around the simulated orthosis) and the real
// talus-bridge --backend udp, talking UDP on the loopback; this test is the controller on DDS.
// Counters are compared exactly against what the emulator injected; output must stay zero
// whenever a safety condition says so, on both sides of the link.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <thread>

#include "child_process.hpp"
#include "talus/bus.hpp"
#include "talus/clock.hpp"

using namespace talus;
using namespace talus::testing;
using namespace std::chrono_literals;

namespace {

constexpr int64_t kMs = 1'000'000;

uint16_t free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a));
  socklen_t len = sizeof(a);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

// "key=value" pairs of the line of `text` that starts with `prefix` (the last such line).
std::map<std::string, double> parse_counters(const std::string& text, const std::string& prefix) {
  std::map<std::string, double> out;
  const auto pos = text.rfind(prefix);
  if (pos == std::string::npos) return out;
  std::istringstream line(text.substr(pos + prefix.size(), text.find('\n', pos) - pos - prefix.size()));
  std::string token;
  while (line >> token) {
    const auto eq = token.find('=');
    if (eq != std::string::npos) out[token.substr(0, eq)] = std::stod(token.substr(eq + 1));
  }
  return out;
}

int count_lines_with(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// What the test saw on talus/left/sensor_sample.
struct Seen {
  uint64_t samples = 0;
  int64_t first_rx_ns = 0, last_rx_ns = 0;
  msg::SensorSample last;
  uint64_t hw_time_not_increasing = 0;  // a sample older than or equal to its predecessor
  uint64_t hw_time_off_grid = 0;        // not a whole tick: a garbled frame became a sample
  uint64_t nonfinite = 0;
  uint64_t output_nonzero = 0;  // samples whose interval had current applied
  double max_abs_applied_a = 0.0;
  double rate_hz() const { return samples > 1 ? (samples - 1) * 1e9 / double(last_rx_ns - first_rx_ns) : 0.0; }
};

class UdpEndToEnd : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = unique_domain_id();
    bridge_port_ = free_udp_port();
    device_port_ = free_udp_port();
    while (device_port_ == bridge_port_) device_port_ = free_udp_port();
    dir_ = "/tmp/talus-udp-e2e-" + std::to_string(getpid()) + "-" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(dir_);
    std::filesystem::copy(std::string(TALUS_SOURCE_DIR) + "/config", dir_, std::filesystem::copy_options::recursive);
    estop_file_ = dir_ + "/estop";
    env_ = test_env(domain_);
    for (const auto& [k, v] : env_) setenv(k.c_str(), v.c_str(), 1);
    sys_ = load_system_config(std::string(TALUS_SOURCE_DIR) + "/config/talus.yaml");
    participant_ = std::make_unique<bus::Participant>(sys_, "udp-e2e-test");
    samples_ = participant_->reader(topics::sensor_sample(msg::DEVICE_LEFT));
    commands_ = participant_->writer(topics::actuator_command(msg::DEVICE_LEFT));
  }

  void TearDown() override {
    if (bridge_) {
      EXPECT_EQ(bridge_->stop(), 0) << bridge_->output();
    }
    if (emulator_) {
      EXPECT_EQ(emulator_->stop(), 0) << emulator_->output();
    }
    std::filesystem::remove_all(dir_);
  }

  // The shipped bridge.yaml with this test's ports, backend udp and (test only) the armed switch.
  void start_bridge(bool assume_armed, const std::vector<std::pair<std::string, std::string>>& edits = {}) {
    std::ifstream in(std::string(TALUS_SOURCE_DIR) + "/config/bridge.yaml");  // edits start from the shipped file
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto replace = [&](const std::string& a, const std::string& b) {
      const auto pos = text.find(a);
      ASSERT_NE(pos, std::string::npos) << a;
      text.replace(pos, a.size(), b);
    };
    replace("backend: simulated", "backend: udp");
    replace("bind_port: 27001", "bind_port: " + std::to_string(bridge_port_));
    replace("device_port: 27002", "device_port: " + std::to_string(device_port_));
    if (assume_armed) replace("assume_armed_for_tests: false", "assume_armed_for_tests: true");
    for (const auto& [a, b] : edits) replace(a, b);
    std::ofstream(dir_ + "/bridge.yaml") << text;
    bridge_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{bin("talus-bridge"), "--config", dir_ + "/bridge.yaml", "--log-level", "info"}, env_);
    // Start the device only once the bridge ticks, so every frame sent is a frame it judges.
    wait_for_output(*bridge_, "device-paced mode");
  }

  void start_emulator(std::vector<std::string> extra) {
    std::vector<std::string> argv{bin("talus-udp-emulator"),
                                  "--port",
                                  std::to_string(device_port_),
                                  "--bridge-port",
                                  std::to_string(bridge_port_),
                                  "--preset",
                                  "thesis"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    emulator_ = std::make_unique<ChildProcess>(argv, env_);
  }

  void wait_for_output(ChildProcess& p, const std::string& what) {
    const int64_t end = monotonic_ns() + 20'000 * kMs;
    while (p.output().find(what) == std::string::npos) {
      ASSERT_LT(monotonic_ns(), end) << "never printed '" << what << "':\n" << p.output();
      ASSERT_TRUE(p.running()) << p.output();
      std::this_thread::sleep_for(20ms);
    }
  }

  // Acts as the controller (answers every sample with `amps`) until `done(seen)` or 30 s.
  Seen control(double amps, const std::function<bool(const Seen&)>& done, bool answer = true) {
    Seen seen;
    msg::SensorSample s;
    int64_t prev_hw = -1;
    const int64_t give_up = monotonic_ns() + 30'000 * kMs;
    while (!done(seen) && monotonic_ns() < give_up) {
      if (!samples_->wait(5ms)) continue;
      while (samples_->take(s)) {
        const int64_t now = monotonic_ns();
        if (!seen.samples) seen.first_rx_ns = now;
        seen.last_rx_ns = now;
        ++seen.samples;
        if (s.hw_time_ns() <= prev_hw) ++seen.hw_time_not_increasing;
        if (s.hw_time_ns() % kMs != 0) ++seen.hw_time_off_grid;
        prev_hw = s.hw_time_ns();
        const double v[] = {s.heel_position_m(), s.transmission_position_m(), s.spring_deflection_m(),
                            s.motor_current_a(), s.arch_fsr_v()};
        for (double x : v) seen.nonfinite += !std::isfinite(x);
        if (s.applied_current_a() != 0.0) ++seen.output_nonzero;
        seen.max_abs_applied_a = std::max(seen.max_abs_applied_a, std::abs(s.applied_current_a()));
        seen.last = s;
        if (!answer) continue;
        msg::ActuatorCommand c;
        c.device_id(msg::DEVICE_LEFT);
        c.sequence_number(s.sequence_number());
        c.sample_sequence_number(s.sequence_number());
        c.mode(msg::MODE_TRACKING);
        c.motor_current_a(amps);
        commands_->write(c);
      }
    }
    return seen;
  }

  // Controls until the emulator has exited and its last frame was published; returns its counters.
  std::map<std::string, double> control_until_emulator_done(double amps, Seen& seen) {
    seen = control(amps, [&](const Seen&) { return !emulator_->running(); });
    EXPECT_EQ(emulator_->wait(10'000ms), 0) << emulator_->output();
    auto emu = parse_counters(emulator_->output(), "talus-udp-emulator counters:");
    EXPECT_FALSE(emu.empty()) << emulator_->output();
    const auto last_hw = static_cast<int64_t>(emu["last_hw_time_ns"]);
    const bool have_last = seen.samples && seen.last.hw_time_ns() == last_hw;
    const Seen tail =
        control(amps, [&](const Seen& t) { return have_last || (t.samples && t.last.hw_time_ns() == last_hw); });
    if (tail.samples) {
      seen.samples += tail.samples;
      seen.last = tail.last;
      seen.hw_time_not_increasing += tail.hw_time_not_increasing;
      seen.hw_time_off_grid += tail.hw_time_off_grid;
      seen.nonfinite += tail.nonfinite;
      seen.output_nonzero += tail.output_nonzero;
      seen.max_abs_applied_a = std::max(seen.max_abs_applied_a, tail.max_abs_applied_a);
    }
    EXPECT_EQ(seen.last.hw_time_ns(), last_hw) << "the emulator's final frame was never published";
    return emu;
  }

  std::map<std::string, double> stop_bridge_and_summary() {
    EXPECT_EQ(bridge_->stop(), 0) << bridge_->output();
    const auto out = bridge_->output();
    auto summary = parse_counters(out, "udp summary:");
    EXPECT_FALSE(summary.empty()) << out;
    bridge_.reset();
    return summary;
  }

  int domain_ = 0;
  uint16_t bridge_port_ = 0, device_port_ = 0;
  std::string dir_, estop_file_;
  std::map<std::string, std::string> env_;
  SystemConfig sys_;
  std::unique_ptr<bus::Participant> participant_;
  std::unique_ptr<bus::Reader<msg::SensorSample>> samples_;
  std::unique_ptr<bus::Writer<msg::ActuatorCommand>> commands_;
  std::unique_ptr<ChildProcess> bridge_, emulator_;
};

}  // namespace

TEST_F(UdpEndToEnd, CleanStreamBecomesSamplesAndCommandsDriveTheDevice) {
  start_bridge(/*assume_armed=*/true);
  start_emulator({"--ticks", "2000"});
  Seen seen;
  auto emu = control_until_emulator_done(1.0, seen);
  const auto& c = seen.last.counters();
  const auto udp = stop_bridge_and_summary();
  std::printf(
      "[ bench    ] clean link: %.0f samples/s seen on DDS (%llu samples), bridge accepted %.0f of %.0f "
      "frames (superseded %.0f), device drove %.0f of %.0f ticks\n",
      seen.rate_hz(), static_cast<unsigned long long>(seen.samples), udp.at("accepted"), emu["frames"],
      udp.at("superseded"), emu["ticks_driven"], emu["ticks"]);

  EXPECT_EQ(emu["datagrams_sent"], emu["frames"]);
  EXPECT_EQ(udp.at("datagrams"), emu["datagrams_sent"]) << "every datagram reached the bridge";
  EXPECT_EQ(udp.at("accepted") + udp.at("superseded") + udp.at("backlog_at_start"), udp.at("datagrams"))
      << "every frame used or counted";
  EXPECT_EQ(c.frames_corrupt(), 0u);
  EXPECT_EQ(c.frames_duplicate(), 0u);
  EXPECT_EQ(c.frames_missing(), 0u);
  EXPECT_EQ(c.frames_late(), udp.at("superseded"));
  EXPECT_EQ(seen.hw_time_not_increasing + seen.hw_time_off_grid + seen.nonfinite, 0u);
  EXPECT_GT(seen.output_nonzero, 0u) << "the gate never opened";
  EXPECT_EQ(seen.max_abs_applied_a, 1.0);
  EXPECT_FALSE(seen.last.truth().present()) << "a device has no ground truth";
  EXPECT_EQ(emu["commands_invalid"] + emu["commands_foreign"], 0);
  EXPECT_GT(emu["ticks_driven"], 0) << emulator_->output();
  EXPECT_EQ(emu["max_current_a"], 1.0) << "the device applied exactly what was commanded";
}

TEST_F(UdpEndToEnd, InjectedFaultsAreCountedExactlyAndNeverBecomeSamples) {
  start_bridge(/*assume_armed=*/true);
  start_emulator({"--ticks", "2500", "--corrupt-every", "37", "--duplicate-every", "41", "--drop-every", "43",
                  "--reorder-every", "47", "--bad-version-every", "53", "--truncate-every", "59"});
  Seen seen;
  auto emu = control_until_emulator_done(1.0, seen);
  const auto c = seen.last.counters();
  const auto udp = stop_bridge_and_summary();
  std::printf(
      "[ bench    ] faulty link: %.0f samples/s seen; injected corrupt %.0f, bad version %.0f, truncated %.0f, "
      "dropped %.0f, reordered %.0f, duplicated %.0f; bridge counters corrupt %u late %u duplicate %u "
      "missing %u (superseded %.0f)\n",
      seen.rate_hz(), emu["corrupted"], emu["bad_version"], emu["truncated"], emu["dropped"], emu["reordered"],
      emu["duplicated"], c.frames_corrupt(), c.frames_late(), c.frames_duplicate(), c.frames_missing(),
      udp.at("superseded"));

  for (const char* k : {"corrupted", "bad_version", "truncated", "dropped", "reordered", "duplicated"}) {
    EXPECT_GT(emu[k], 10) << k;
  }
  // What the device injected, as a receiver keeping sequence order must count it.
  EXPECT_EQ(c.frames_corrupt(), emu["expect_corrupt"]);
  EXPECT_EQ(c.frames_corrupt(), emu["corrupted"] + emu["bad_version"] + emu["truncated"]);
  EXPECT_EQ(c.frames_duplicate(), emu["expect_duplicate"]);
  EXPECT_EQ(c.frames_duplicate(), emu["duplicated"]);
  EXPECT_EQ(c.frames_missing(), emu["expect_missing"]);
  EXPECT_EQ(c.frames_late(), emu["expect_late"] + udp.at("superseded"));
  EXPECT_EQ(udp.at("crc"), emu["corrupted"]);
  EXPECT_EQ(udp.at("version"), emu["bad_version"]);
  EXPECT_EQ(udp.at("length"), emu["truncated"]);
  EXPECT_EQ(udp.at("datagrams"), emu["datagrams_sent"]);
  // Nothing refused became a sample: every published one is a whole, finite, newer tick.
  EXPECT_EQ(seen.hw_time_not_increasing, 0u);
  EXPECT_EQ(seen.hw_time_off_grid, 0u);
  EXPECT_EQ(seen.nonfinite, 0u);
  // Every valid datagram was used, superseded, late or a duplicate: none went unaccounted.
  EXPECT_EQ(
      udp.at("accepted") + udp.at("superseded") + udp.at("backlog_at_start") + udp.at("late") + udp.at("duplicate"),
      udp.at("datagrams") - udp.at("corrupt"));
  EXPECT_EQ(udp.at("backlog_at_start"), 0) << "the device started after the bridge ticked";
  EXPECT_GT(seen.output_nonzero, 0u) << "faults on the link must not stop a healthy loop";
  EXPECT_EQ(emu["max_current_a"], 1.0);
}

TEST_F(UdpEndToEnd, WithoutTheSupervisorOutputStaysZeroOnBothSides) {
  start_bridge(/*assume_armed=*/false);
  start_emulator({"--ticks", "1500", "--corrupt-every", "29", "--duplicate-every", "31", "--reorder-every", "37"});
  Seen seen;
  auto emu = control_until_emulator_done(2.0, seen);
  stop_bridge_and_summary();
  EXPECT_GT(seen.samples, 0u);
  EXPECT_EQ(seen.output_nonzero, 0u);
  EXPECT_EQ(seen.max_abs_applied_a, 0.0);
  EXPECT_EQ(seen.last.output_gate(), msg::GATE_SUPERVISOR_STALE);
  EXPECT_EQ(emu["commands_enabled"], 0) << "the bridge sent the device an enabled command";
  EXPECT_EQ(emu["ticks_driven"], 0);
  EXPECT_EQ(emu["max_current_a"], 0);
  EXPECT_GT(emu["commands_applied"], 0) << "commands did arrive (disabled, zero)";
}

TEST_F(UdpEndToEnd, HardwareEstopInTheFrameForcesZero) {
  start_bridge(/*assume_armed=*/true);
  start_emulator({"--estop-file", estop_file_});
  Seen seen = control(1.0, [](const Seen& s) { return s.last.output_gate() == msg::GATE_OPEN && s.samples > 200; });
  ASSERT_EQ(seen.last.output_gate(), msg::GATE_OPEN) << bridge_->output();
  std::ofstream(estop_file_) << "pressed";
  seen = control(1.0, [](const Seen& s) { return s.samples > 300; });
  EXPECT_TRUE(seen.last.hw_estop_active());
  EXPECT_EQ(seen.last.output_gate(), msg::GATE_HARDWARE_ESTOP);
  EXPECT_EQ(seen.last.applied_current_a(), 0.0);
  EXPECT_EQ(emulator_->stop(), 0);
  const auto emu = parse_counters(emulator_->output(), "talus-udp-emulator counters:");
  emulator_.reset();
  EXPECT_EQ(emu.at("last_current_a"), 0.0) << "the device was left driving under e-stop";
  EXPECT_GT(emu.at("ticks_driven"), 0);
}

TEST_F(UdpEndToEnd, DeviceWatchdogZeroesWhenTheBridgeDies) {
  start_bridge(/*assume_armed=*/true);
  start_emulator({});
  const Seen seen =
      control(1.0, [](const Seen& s) { return s.last.output_gate() == msg::GATE_OPEN && s.samples > 200; });
  ASSERT_EQ(seen.last.applied_current_a(), 1.0) << bridge_->output();
  bridge_->signal(SIGKILL);  // no safe_stop: only the device's own watchdog can zero the current
  bridge_->wait(5000ms);
  bridge_.reset();
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(emulator_->stop(), 0);
  const auto emu = parse_counters(emulator_->output(), "talus-udp-emulator counters:");
  EXPECT_GT(emu.at("ticks_driven"), 0);
  EXPECT_GE(emu.at("watchdog_trips"), 1) << emulator_->output();
  EXPECT_EQ(emu.at("last_current_a"), 0.0);
  EXPECT_NE(emulator_->output().find("watchdog: no valid command"), std::string::npos);
  emulator_.reset();
}

TEST_F(UdpEndToEnd, DeviceSilenceIsReportedOnceAndTheStreamResumes) {
  // 100 ms rather than the shipped 20 ms, so a loaded test machine does not add episodes.
  start_bridge(/*assume_armed=*/true, {{"device_timeout_ms: 20", "device_timeout_ms: 100"}});
  start_emulator({});
  Seen seen = control(1.0, [](const Seen& s) { return s.last.output_gate() == msg::GATE_OPEN && s.samples > 200; });
  ASSERT_EQ(seen.last.output_gate(), msg::GATE_OPEN) << bridge_->output();
  const int silent_before = count_lines_with(bridge_->output(), "device silent");
  const int64_t hw_before = seen.last.hw_time_ns();
  emulator_->signal(SIGSTOP);  // the device freezes: no frames for 500 ms
  std::this_thread::sleep_for(500ms);
  emulator_->signal(SIGCONT);
  seen = control(1.0, [&](const Seen& s) { return s.last.hw_time_ns() > hw_before + 200 * kMs; });
  EXPECT_GT(seen.last.hw_time_ns(), hw_before + 200 * kMs) << "the stream did not resume";
  const std::string out = bridge_->output();
  EXPECT_EQ(count_lines_with(out, "device silent"), silent_before + 1) << out;
  EXPECT_NE(out.find("streaming again"), std::string::npos);
  const auto udp = stop_bridge_and_summary();
  EXPECT_GT(udp.at("silent_commands"), 0);
}

TEST_F(UdpEndToEnd, DeviceFollowsABridgeThatRestarted) {
  start_bridge(/*assume_armed=*/true);
  start_emulator({});
  Seen seen = control(1.0, [](const Seen& s) { return s.last.output_gate() == msg::GATE_OPEN && s.samples > 300; });
  ASSERT_EQ(seen.last.output_gate(), msg::GATE_OPEN) << bridge_->output();
  EXPECT_EQ(bridge_->stop(), 0) << bridge_->output();  // safe_stop: a disabled zero command
  bridge_.reset();
  // The new bridge numbers its commands from 1 again; the device must not take them for late
  // ones forever.
  start_bridge(/*assume_armed=*/true);
  seen = control(1.5, [](const Seen& s) { return s.last.output_gate() == msg::GATE_OPEN && s.samples > 300; });
  ASSERT_EQ(seen.last.output_gate(), msg::GATE_OPEN) << bridge_->output();
  EXPECT_EQ(emulator_->stop(), 0);
  const auto emu = parse_counters(emulator_->output(), "talus-udp-emulator counters:");
  emulator_.reset();
  EXPECT_EQ(emu.at("command_resyncs"), 1) << "the device never followed the new bridge";
  EXPECT_EQ(emu.at("max_current_a"), 1.5) << "the new bridge's 1.5 A never reached the motor";
}
