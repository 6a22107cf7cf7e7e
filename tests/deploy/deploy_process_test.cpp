// Deployment with real processes on this machine: talus-launch MANIFEST --host NAME starts a
// host's processes and restarts a crashed controller only into a system that is not armed
// (never re-arming it); --status finds every process from its heartbeats alone; a second
// bridge for a device refuses to start and names the host that has one; on a bilateral rig a
// trip on one side zeroes both. Timing is never asserted: waits are generous for a loaded host.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include "deploy_support.hpp"
#include "talus/bus.hpp"
#include "talus/process.hpp"

using namespace talus;
using namespace talus::testing;
using namespace std::chrono_literals;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

// The rig as a test sees it over DDS.
class Observer {
 public:
  explicit Observer(const SystemConfig& sys) : p_(sys, "deploy-test") {
    status_ = p_.reader(topics::safety_status());
    for (const auto& d : sys.devices) samples_.push_back({d.id, p_.reader(topics::sensor_sample(d.id)), {}});
  }
  void poll() {
    msg::SafetyStatus st;
    while (status_->take(st)) {
      status_seen_ = true;
      last_status_ = st;
    }
    for (auto& s : samples_) {
      msg::SensorSample x;
      while (s.reader->take(x)) s.last = x;
    }
  }
  bool state_is(msg::SafetyState s) {
    poll();
    return status_seen_ && last_status_.state() == s;
  }
  const msg::SafetyStatus& status() const { return last_status_; }
  const msg::SensorSample& sample(msg::DeviceId d) {
    for (auto& s : samples_) {
      if (s.id == d) return s.last;
    }
    throw std::logic_error("no such device");
  }
  // Armed and the bridge applies current (the law is driving).
  bool driving(msg::DeviceId d) {
    poll();
    return state_is(msg::SAFETY_STATE_ARMED) && sample(d).output_gate() == msg::GATE_OPEN &&
           std::abs(sample(d).applied_current_a()) > 0.0;
  }

 private:
  struct Dev {
    msg::DeviceId id;
    std::unique_ptr<bus::Reader<msg::SensorSample>> reader;
    msg::SensorSample last;
  };
  bus::Participant p_;
  std::unique_ptr<bus::Reader<msg::SafetyStatus>> status_;
  std::vector<Dev> samples_;
  msg::SafetyStatus last_status_;
  bool status_seen_ = false;
};

class HostLaunch : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test process: Fast DDS loads one profiles file per process.
    dir_ = "/tmp/talus-deploy-test-" + std::to_string(getpid());
    fs::remove_all(dir_);
    ASSERT_NO_FATAL_FAILURE(make_test_config(dir_, true));
    env_ = test_env(unique_domain_id());
    env_["TALUS_CONFIG_DIR"] = dir_ + "/config";
    for (const auto& [k, v] : env_) setenv(k.c_str(), v.c_str(), 1);
  }
  void TearDown() override {
    if (HasFailure() && launch_) std::cerr << "---- talus-launch\n" << tail_of(launch_->output()) << "\n";
    launch_.reset();
    if (HasFailure()) print_process_logs();
    fs::remove_all(dir_);
  }

  // A one-host deployment of `devices` (supervisor, and a bridge + controller per device).
  std::string manifest(const std::vector<std::string>& devices, const std::string& system = "talus.yaml") {
    std::string m = "name: test\ndomain_id: 0\nsystem: " + system + "\ndevices: [";
    for (std::size_t i = 0; i < devices.size(); ++i) m += (i ? ", " : "") + devices[i];
    m += "]\ndiscovery:\n  mode: multicast\nhosts:\n  - name: local\n    address: 127.0.0.1\n    processes:\n"
         "      - name: supervisor\n        program: talus-supervisor\n";
    for (const auto& d : devices) {
      m += "      - name: bridge-" + d + "\n        program: talus-bridge\n        device: " + d + "\n";
      m += "      - name: controller-" + d + "\n        program: talus-controller\n        device: " + d +
           "\n        restart: on-failure\n        restart_delay_s: 0.5\n";
    }
    const std::string f = dir_ + "/config/deploy/test.yaml";
    std::ofstream(f) << m;
    return f;
  }

  void start_launch(const std::string& manifest_file, double seconds) {
    launch_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{bin("talus-launch"), manifest_file, "--host", "local", "--duration",
                                 std::to_string(seconds), "--trials-dir", dir_ + "/trials"},
        env_);
  }

  int cli(const std::string& tool) {
    ChildProcess p({bin("talus-" + tool), "--operator", "tester", "--reason", "deploy test", "--timeout", "15"}, env_);
    const int rc = p.wait(30s);
    if (rc != 0) std::cerr << tool << ": " << p.output();
    return rc;
  }

  // Arms, retrying while the pre-arm checks still wait for fresh data.
  bool arm_when_ready() {
    return wait_until([&] { return cli("arm") == 0; }, 60s);
  }

  // What the launched processes logged (their trial's logs/), to say why a rig did not drive.
  void print_process_logs() const {
    if (!fs::exists(dir_ + "/trials")) return;
    for (const auto& e : fs::recursive_directory_iterator(dir_ + "/trials")) {
      if (e.path().extension() != ".log" || e.path().parent_path().filename() != "logs") continue;
      std::ifstream in(e.path());
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      // Start-up and the end: a process that repeats one line (refused arms) hides its start otherwise.
      const std::string shown = text.size() <= 5000 ? text : text.substr(0, 2500) + "\n[...]\n" + tail_of(text, 2500);
      std::cerr << "---- " << e.path().string() << "\n" << shown << "\n";
    }
  }

  std::string dir_;
  std::map<std::string, std::string> env_;
  std::unique_ptr<ChildProcess> launch_;
};

}  // namespace

TEST_F(HostLaunch, RestartsACrashedControllerOnlyIntoADisarmedSystemAndNeverRearms) {
  const std::string m = manifest({"left"});
  {
    ChildProcess status({bin("talus-launch"), m, "--status", "--status-seconds", "1"}, env_);
    EXPECT_EQ(status.wait(30s), 1) << "nothing runs yet";
    EXPECT_THAT(status.output(), HasSubstr("controller-left: MISSING (no heartbeat)"));
  }
  start_launch(m, 120);
  const SystemConfig sys = load_system_config(dir_ + "/config/talus.yaml");
  Observer rig(sys);
  ASSERT_TRUE(wait_until([&] { return rig.state_is(msg::SAFETY_STATE_DISARMED); }, 60s));
  {
    std::string out;
    const bool all_up = wait_until(
        [&] {
          ChildProcess status({bin("talus-launch"), m, "--status", "--status-seconds", "1.5"}, env_);
          const int rc = status.wait(30s);
          out = status.output();
          return rc == 0;
        },
        60s);
    ASSERT_TRUE(all_up) << out;
    std::cout << "note (timing, not asserted): " << out.substr(0, 1500) << "\n";
    EXPECT_THAT(out, HasSubstr("bridge-left: up on " + hostname()));
    EXPECT_THAT(out, HasSubstr("all processes up"));
  }
  ASSERT_TRUE(arm_when_ready());
  ASSERT_TRUE(wait_until([&] { return rig.driving(msg::DEVICE_LEFT); }, 20s));

  const pid_t first = started_pid(launch_->output(), "controller-left");
  ASSERT_GT(first, 0) << launch_->output();
  ASSERT_EQ(::kill(first, SIGKILL), 0);
  ASSERT_TRUE(wait_until([&] { return started_pid(launch_->output(), "controller-left") != first; }, 30s))
      << "the launcher did not restart the controller";
  const pid_t second = started_pid(launch_->output(), "controller-left");
  EXPECT_THAT(launch_->output(), HasSubstr("controller-left restarted into a"));
  // From the restart on, nothing moves until an operator says so: for 3 s the rig is not
  // ARMED and the bridge applies zero.
  const auto end = std::chrono::steady_clock::now() + 3s;
  bool ever_armed = false, ever_current = false;
  while (std::chrono::steady_clock::now() < end) {
    rig.poll();
    ever_armed = ever_armed || rig.status().state() == msg::SAFETY_STATE_ARMED;
    ever_current = ever_current || rig.sample(msg::DEVICE_LEFT).applied_current_a() != 0.0;
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_FALSE(ever_armed) << "re-armed without the operator";
  EXPECT_FALSE(ever_current) << "current applied after the controller's crash without a new arm";
  EXPECT_EQ(started_pid(launch_->output(), "controller-left"), second);

  // The operator resets and arms: the restarted controller drives again.
  if (rig.state_is(msg::SAFETY_STATE_TRIPPED)) {
    ASSERT_EQ(cli("reset"), 0);
  }
  ASSERT_TRUE(arm_when_ready());
  ASSERT_TRUE(wait_until([&] { return rig.driving(msg::DEVICE_LEFT); }, 20s));
  launch_->signal(SIGINT);
  EXPECT_EQ(launch_->wait(60s), 1) << "one unplanned exit (the killed controller)";
  EXPECT_THAT(launch_->output(), HasSubstr("local stopped; 1 unplanned exit(s)"));
}

TEST_F(HostLaunch, ASecondBridgeForADeviceRefusesAndNamesTheHostThatHasIt) {
  ChildProcess first({bin("talus-bridge"), "--device", "left"}, env_);
  const SystemConfig sys = load_system_config(dir_ + "/config/talus.yaml");
  Observer rig(sys);
  ASSERT_TRUE(wait_until([&] { return rig.poll(), rig.sample(msg::DEVICE_LEFT).sequence_number() > 0; }, 30s))
      << first.output();
  ChildProcess second({bin("talus-bridge"), "--device", "left"}, env_);
  const int rc = second.wait(30s);
  EXPECT_NE(rc, 0);
  EXPECT_NE(rc, -1) << "still running";
  EXPECT_THAT(second.output(), HasSubstr("device left already has a bridge: on host " + hostname() + " (pid " +
                                         std::to_string(first.pid())));
  EXPECT_TRUE(first.running());
}

TEST_F(HostLaunch, BilateralTripOnOneSideStopsBoth) {
  // The shipped bilateral system file, beside talus.yaml (one profiles path per process).
  const std::string bilateral = dir_ + "/config/talus-bilateral.yaml";
  fs::copy_file(dir_ + "/config/deploy/bilateral-talus.yaml", bilateral);
  ASSERT_NO_FATAL_FAILURE(
      replace_in_file(bilateral, "dds_profiles: ../fastdds_profiles.xml", "dds_profiles: fastdds_profiles.xml"));
  ASSERT_NO_FATAL_FAILURE(replace_in_file(bilateral, "  dir: ../security", "  dir: security"));
  const std::string m = manifest({"left", "right"}, "talus-bilateral.yaml");
  start_launch(m, 120);
  const SystemConfig sys = load_system_config(bilateral);
  ASSERT_EQ(sys.devices.size(), 2u);
  Observer rig(sys);
  ASSERT_TRUE(wait_until([&] { return rig.state_is(msg::SAFETY_STATE_DISARMED); }, 60s));
  ASSERT_TRUE(arm_when_ready());
  ASSERT_TRUE(wait_until([&] { return rig.driving(msg::DEVICE_LEFT) && rig.driving(msg::DEVICE_RIGHT); }, 30s))
      << "both sides tracked; rig: " << rig.status().state_reason();
  // The right controller stops answering (SIGSTOP: alive for the OS, silent on the network).
  const pid_t right = started_pid(launch_->output(), "controller-right");
  ASSERT_GT(right, 0);
  ASSERT_EQ(::kill(right, SIGSTOP), 0);
  ASSERT_TRUE(wait_until([&] { return rig.state_is(msg::SAFETY_STATE_TRIPPED); }, 30s));
  bool right_named = false;
  for (const auto& t : rig.status().latched_trips()) right_named = right_named || t.device_id() == msg::DEVICE_RIGHT;
  EXPECT_TRUE(right_named) << "the trip names the right side";
  // Both sides at zero: the left law is fine, but nothing moves while the rig is tripped.
  ASSERT_TRUE(wait_until(
      [&] {
        rig.poll();
        return rig.sample(msg::DEVICE_LEFT).applied_current_a() == 0.0 &&
               rig.sample(msg::DEVICE_RIGHT).applied_current_a() == 0.0 &&
               rig.sample(msg::DEVICE_LEFT).output_gate() != msg::GATE_OPEN;
      },
      10s));
  ::kill(right, SIGCONT);
  std::this_thread::sleep_for(1s);
  rig.poll();
  EXPECT_TRUE(rig.state_is(msg::SAFETY_STATE_TRIPPED)) << "latched until a reset";
  EXPECT_EQ(rig.sample(msg::DEVICE_LEFT).applied_current_a(), 0.0);
  launch_->signal(SIGINT);
  launch_->wait(60s);
}
