// Three hosts on one machine: network namespaces `rig` (talus-bridge), `ctl` (talus-controller)
// and `op` (talus-supervisor + talus-record), each joined by a veth pair to a Linux bridge,
// each started by `talus-launch MANIFEST --host NAME` as on a lab machine. The test's own
// participant sits on the bridge too (the root namespace) and watches every sample.
//
// The faults: the controller's link cut (the bridge's watchdog zeroes the output, the
// supervisor trips COMMAND_STALE), the supervisor's link cut (the bridge's dead-man zeroes
// it), links restored (the trip stays latched until a reset), 5 % random loss on the
// controller's link (nftables `numgen random`; no netem on this kernel), and discovery through
// two Fast DDS discovery servers with multicast dropped, the primary killed mid-trial.
// Each fault prints the time from the fault to the first zero-output sample (the bridge's
// own CLOCK_REALTIME stamp; one machine, one clock). Times are printed, never asserted.
//
// Needs root (CAP_NET_ADMIN) and nft; skips with a message otherwise. Everything it creates
// (namespaces, veths, the bridge) carries this process's pid and is removed in TearDown, also
// when a test fails.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <atomic>
#include <cstdlib>
#include <mutex>
#include <thread>

#include "deploy_support.hpp"
#include "talus/bus.hpp"
#include "talus/clock.hpp"

using namespace talus;
using namespace talus::testing;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

// Runs a shell command; its exit code.
int sh(const std::string& cmd, bool quiet = false) {
  const std::string c = quiet ? cmd + " >/dev/null 2>&1" : cmd;
  const int rc = std::system(c.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

const char* gate_text(msg::OutputGate g) {
  switch (g) {
    case msg::GATE_OPEN:
      return "open";
    case msg::GATE_NO_COMMAND:
      return "no command";
    case msg::GATE_COMMAND_STALE:
      return "command stale (watchdog)";
    case msg::GATE_NOT_ARMED:
      return "not armed";
    case msg::GATE_SUPERVISOR_STALE:
      return "supervisor stale (dead-man)";
    case msg::GATE_HARDWARE_ESTOP:
      return "hardware e-stop";
    case msg::GATE_COMMAND_REJECTED:
      return "command rejected";
    case msg::GATE_CONTROLLER_ZERO:
      return "controller sent zero";
    case msg::GATE_SUPERVISOR_CONFLICT:
      return "supervisor conflict";
    case msg::GATE_COMMAND_CONFLICT:
      return "command conflict";
  }
  return "?";
}

struct Host {
  std::string name, ns, veth, addr;
};

// Every sample the bridge publishes, as seen from the root namespace, and the commands.
class Watch {
 public:
  explicit Watch(const SystemConfig& sys) : p_(sys, "netns-test") {
    samples_ = p_.reader(topics::sensor_sample(msg::DEVICE_LEFT), bus::ReaderRole::Record);
    commands_ = p_.reader(topics::actuator_command(msg::DEVICE_LEFT), bus::ReaderRole::Record);
    status_ = p_.reader(topics::safety_status());
    thread_ = std::thread([this] { run(); });
  }
  ~Watch() {
    stop_ = true;
    thread_.join();
  }
  // From now on, note the first sample with zero output published after `fault_real_ns`.
  void mark_fault() {
    std::lock_guard<std::mutex> l(m_);
    fault_ns_ = realtime_ns();
    zero_at_ns_ = 0;
    nonzero_after_fault_ = 0;
  }
  // The fault command returned (the link went down somewhere between mark_fault and this).
  void mark_fault_done() {
    std::lock_guard<std::mutex> l(m_);
    fault_done_ns_ = realtime_ns();
  }
  // The fault command's own duration [ms] (fork + exec of ip on a loaded host).
  double fault_command_ms() {
    std::lock_guard<std::mutex> l(m_);
    return (fault_done_ns_ - fault_ns_) * 1e-6;
  }
  // From the fault command's return to zero output [ms], or < 0 if not yet.
  double done_to_zero_ms() {
    std::lock_guard<std::mutex> l(m_);
    return zero_at_ns_ ? (zero_at_ns_ - fault_done_ns_) * 1e-6 : -1;
  }
  // Fault to zero output [ms], or < 0 if not yet.
  double fault_to_zero_ms() {
    std::lock_guard<std::mutex> l(m_);
    return zero_at_ns_ ? (zero_at_ns_ - fault_ns_) * 1e-6 : -1;
  }
  uint64_t nonzero_after_fault() {
    std::lock_guard<std::mutex> l(m_);
    return nonzero_after_fault_;
  }
  // The bridge's reason for that first zero sample.
  msg::OutputGate zero_gate() {
    std::lock_guard<std::mutex> l(m_);
    return zero_gate_;
  }
  msg::SensorSample last() {
    std::lock_guard<std::mutex> l(m_);
    return last_;
  }
  msg::SafetyStatus status() {
    std::lock_guard<std::mutex> l(m_);
    return st_;
  }
  bool state_is(msg::SafetyState s) {
    std::lock_guard<std::mutex> l(m_);
    return have_status_ && st_.state() == s;
  }
  bool driving() {
    std::lock_guard<std::mutex> l(m_);
    return have_status_ && st_.state() == msg::SAFETY_STATE_ARMED && last_.output_gate() == msg::GATE_OPEN &&
           last_.applied_current_a() != 0.0;
  }
  bool latched(msg::TripReason r) {
    std::lock_guard<std::mutex> l(m_);
    for (const auto& t : st_.latched_trips()) {
      if (t.reason() == r) return true;
    }
    return false;
  }
  // Since the last reset_counts(): samples with current applied, of those whose command we
  // saw the oldest answered-sample age (ticks), ticks with zero while armed.
  struct Counts {
    uint64_t samples = 0, applied = 0, applied_known = 0, commands = 0, command_gaps = 0;
    uint64_t max_age = 0;
  };
  void reset_counts() {
    std::lock_guard<std::mutex> l(m_);
    counts_ = {};
  }
  Counts counts() {
    std::lock_guard<std::mutex> l(m_);
    return counts_;
  }

 private:
  void run() {
    msg::SensorSample s;
    msg::ActuatorCommand c;
    msg::SafetyStatus st;
    while (!stop_) {
      samples_->wait(std::chrono::milliseconds(20));
      std::lock_guard<std::mutex> l(m_);
      while (commands_->take(c)) {
        if (last_cmd_seq_ && c.sequence_number() > last_cmd_seq_ + 1)
          counts_.command_gaps += c.sequence_number() - last_cmd_seq_ - 1;
        last_cmd_seq_ = c.sequence_number();
        answers_[c.sequence_number() % kRing] = {c.sequence_number(), c.sample_sequence_number()};
        ++counts_.commands;
      }
      while (samples_->take(s)) {
        last_ = s;
        ++counts_.samples;
        // Zero for good: the first zero sample after the last one with current (a loaded host
        // zeroes a single late tick now and then, before or after the fault).
        if (fault_ns_ && s.publish_time_ns() > fault_ns_) {
          if (s.applied_current_a() != 0.0) {
            zero_at_ns_ = 0;
            ++nonzero_after_fault_;
          } else if (!zero_at_ns_) {
            zero_at_ns_ = s.publish_time_ns();
            zero_gate_ = s.output_gate();
          }
        }
        if (s.applied_current_a() != 0.0) {
          ++counts_.applied;
          // The command this sample says was applied: how old was the sample it answered?
          const auto& a = answers_[s.applied_command_sequence_number() % kRing];
          if (a.first == s.applied_command_sequence_number()) {
            ++counts_.applied_known;
            counts_.max_age = std::max<uint64_t>(counts_.max_age, s.sequence_number() - a.second);
          }
        }
      }
      while (status_->take(st)) {
        st_ = st;
        have_status_ = true;
      }
    }
  }
  static constexpr std::size_t kRing = 8192;
  bus::Participant p_;
  std::unique_ptr<bus::Reader<msg::SensorSample>> samples_;
  std::unique_ptr<bus::Reader<msg::ActuatorCommand>> commands_;
  std::unique_ptr<bus::Reader<msg::SafetyStatus>> status_;
  std::mutex m_;
  msg::SensorSample last_;
  msg::SafetyStatus st_;
  bool have_status_ = false;
  int64_t fault_ns_ = 0, zero_at_ns_ = 0, fault_done_ns_ = 0;
  uint64_t nonzero_after_fault_ = 0;
  msg::OutputGate zero_gate_ = msg::GATE_OPEN;
  uint64_t last_cmd_seq_ = 0;
  std::vector<std::pair<uint64_t, uint64_t>> answers_ = std::vector<std::pair<uint64_t, uint64_t>>(kRing);
  Counts counts_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

class Netns : public ::testing::Test {
 protected:
  void SetUp() override {
    if (geteuid() != 0) GTEST_SKIP() << "network namespaces need root (CAP_NET_ADMIN); CI runs this as root";
    if (sh("command -v nft", true) != 0) GTEST_SKIP() << "nft (Debian package nftables) is not installed";
    const int id = getpid() % 100000;
    tag_ = std::to_string(id);
    subnet_ = "10.77." + std::to_string(id % 250) + ".";
    br_ = "tbr" + tag_;
    if (sh("ip link add " + br_ + " type bridge", true) != 0) {
      GTEST_SKIP() << "cannot create a Linux bridge here (no CAP_NET_ADMIN, or a container without it)";
    }
    created_bridge_ = true;
    ASSERT_EQ(sh("ip addr add " + subnet_ + "254/24 dev " + br_ + " && ip link set " + br_ + " up"), 0);
    hosts_ = {{"rig", "talus" + tag_ + "rig", "tv" + tag_ + "r", subnet_ + "1"},
              {"ctl", "talus" + tag_ + "ctl", "tv" + tag_ + "c", subnet_ + "2"},
              {"op", "talus" + tag_ + "op", "tv" + tag_ + "o", subnet_ + "3"}};
    for (const auto& h : hosts_) {
      ASSERT_EQ(sh("ip netns add " + h.ns), 0);
      namespaces_.push_back(h.ns);
      const std::string in = "ip netns exec " + h.ns + " ";
      ASSERT_EQ(
          sh("ip link add " + h.veth + " type veth peer name " + h.veth + "p && ip link set " + h.veth + "p netns " +
             h.ns + " && ip link set " + h.veth + " master " + br_ + " && ip link set " + h.veth + " up"),
          0);
      ASSERT_EQ(sh(in + "ip link set lo up && " + in + "ip addr add " + h.addr + "/24 dev " + h.veth + "p && " + in +
                   "ip link set " + h.veth + "p up && " + in + "ip route add 224.0.0.0/4 dev " + h.veth + "p"),
                0);
    }
    dir_ = "/tmp/talus-netns-test-" + tag_;  // one per process: Fast DDS loads one profiles file per process
    fs::remove_all(dir_);
    ASSERT_NO_FATAL_FAILURE(make_test_config(dir_, true));
    // Three hosts share nothing but the network: no shared memory, no data sharing (on one
    // machine Fast DDS would otherwise carry samples past a cut link).
    const std::string xml = dir_ + "/config/fastdds_profiles.xml";
    ASSERT_NO_FATAL_FAILURE(
        replace_in_file(xml, "        <userTransports>\n          <transport_id>talus_shm</transport_id>\n",
                        "        <userTransports>\n"));
    replace_all_in_file(xml, "<data_sharing><kind>AUTOMATIC</kind></data_sharing>",
                        "<data_sharing><kind>OFF</kind></data_sharing>");
    // ARM and RESET come from the operator's host (op), which the supervisor sees as itself.
    env_ = test_env(unique_domain_id());
    env_["TALUS_CONFIG_DIR"] = dir_ + "/config";
    for (const auto& [k, v] : env_) setenv(k.c_str(), v.c_str(), 1);
    unsetenv("ROS_DISCOVERY_SERVER");
  }

  void TearDown() override {
    if (HasFailure()) {
      for (auto& [name, l] : launchers_)
        std::cerr << "---- talus-launch --host " << name << "\n" << tail_of(l->output(), 4000) << "\n";
    }
    launchers_.clear();  // SIGKILL: each child gets SIGTERM from the kernel (PR_SET_PDEATHSIG)
    watch_.reset();
    std::this_thread::sleep_for(300ms);
    for (const auto& ns : namespaces_) sh("ip netns pids " + ns + " | xargs -r kill -9", true);
    for (const auto& ns : namespaces_) sh("ip netns del " + ns, true);
    if (created_bridge_) sh("ip link del " + br_, true);
    for (const auto& h : hosts_) sh("ip link del " + h.veth, true);
    if (!dir_.empty()) fs::remove_all(dir_);
    unsetenv("ROS_DISCOVERY_SERVER");
  }

  const Host& host(const std::string& name) const {
    for (const auto& h : hosts_) {
      if (h.name == name) return h;
    }
    throw std::logic_error(name);
  }

  std::string manifest(bool discovery_server) {
    std::string m = "name: netns\ndomain_id: 0\ndevices: [left]\ndiscovery:\n";
    if (discovery_server) {
      m += "  mode: server\n  servers:\n    - host: op\n      port: 11811\n    - host: ctl\n      port: 11811\n";
    } else {
      m += "  mode: multicast\n";
    }
    m += "hosts:\n"
         "  - name: rig\n    address: " +
         host("rig").addr + "\n    interface: " + host("rig").veth +
         "p\n    processes:\n"
         "      - name: bridge-left\n        program: talus-bridge\n        device: left\n        config: bridge.yaml\n"
         "  - name: ctl\n    address: " +
         host("ctl").addr + "\n    interface: " + host("ctl").veth +
         "p\n    processes:\n"
         "      - name: controller-left\n        program: talus-controller\n        device: left\n"
         "  - name: op\n    address: " +
         host("op").addr + "\n    interface: " + host("op").veth +
         "p\n    processes:\n"
         "      - name: supervisor\n        program: talus-supervisor\n"
         "      - name: recorder\n        program: talus-record\n        record: true\n"
         "        args: [\"--output-dir\", \"${TRIAL_DIR}\", \"--trial\", \"netns\", \"--operator\", \"test\"]\n";
    const std::string f = dir_ + "/config/deploy/netns.yaml";
    std::ofstream(f) << m;
    return f;
  }

  // Starts every host's talus-launch in its namespace, then the watcher; waits until the
  // supervisor's status arrives and arms from the operator's host.
  void start_and_arm(bool discovery_server) {
    const std::string m = manifest(discovery_server);
    if (discovery_server) {
      // The test's participant is a client of the same servers (multicast is dropped).
      const std::string list = host("op").addr + ":11811;" + host("ctl").addr + ":11811";
      setenv("ROS_DISCOVERY_SERVER", list.c_str(), 1);
    }
    for (const std::string name : {"op", "ctl", "rig"}) {
      launchers_.emplace_back(
          name, std::make_unique<ChildProcess>(
                    std::vector<std::string>{"/usr/sbin/ip", "netns", "exec", host(name).ns, bin("talus-launch"), m,
                                             "--host", name, "--duration", "300", "--trials-dir", dir_ + "/trials"},
                    env_));
    }
    watch_ = std::make_unique<Watch>(load_system_config(dir_ + "/config/talus.yaml"));
    ASSERT_TRUE(wait_until(
        [&] { return watch_->state_is(msg::SAFETY_STATE_DISARMED) && watch_->last().sequence_number() > 0; }, 60s))
        << "no supervisor status or no samples in the root namespace";
    ASSERT_TRUE(wait_until([&] { return operator_cli("arm") == 0; }, 60s)) << "never armed";
    ASSERT_TRUE(wait_until([&] { return watch_->driving(); }, 20s)) << "armed but not driving";
  }

  int operator_cli(const std::string& tool) {
    ChildProcess p({"/usr/sbin/ip", "netns", "exec", host("op").ns, bin("talus-" + tool), "--operator", "tester",
                    "--reason", "netns test", "--timeout", "10"},
                   env_);
    const int rc = p.wait(30s);
    if (rc != 0) std::cerr << tool << ": " << tail_of(p.output(), 1500);
    return rc;
  }

  void link(const std::string& name, bool up) {
    const Host& h = host(name);
    ASSERT_EQ(sh("ip link set " + h.veth + (up ? " up" : " down")), 0);
  }

  // nftables in `name`'s namespace: drop `rule` (nft match) both ways.
  void drop_in(const std::string& name, const std::string& match) {
    const std::string in = "ip netns exec " + host(name).ns + " nft ";
    ASSERT_EQ(sh(in + "add table inet talustest"), 0);
    sh(in + "add chain inet talustest in '{ type filter hook input priority 0; }'", true);
    sh(in + "add chain inet talustest out '{ type filter hook output priority 0; }'", true);
    ASSERT_EQ(sh(in + "'add rule inet talustest in " + match + " drop'"), 0);
    ASSERT_EQ(sh(in + "'add rule inet talustest out " + match + " drop'"), 0);
  }

  void report(const std::string& what) {
    std::printf(
        "[ netns ] %s: zero output %.1f ms after `ip link set down` returned (the command took %.1f ms; "
        "%.1f ms from its start; %llu samples with current after its start; gate of the first zero sample "
        "for good: %s)\n",
        what.c_str(), watch_->done_to_zero_ms(), watch_->fault_command_ms(), watch_->fault_to_zero_ms(),
        (unsigned long long)watch_->nonzero_after_fault(), gate_text(watch_->zero_gate()));
    std::fflush(stdout);
  }

  std::string tag_, subnet_, br_, dir_;
  bool created_bridge_ = false;
  std::vector<Host> hosts_;
  std::vector<std::string> namespaces_;
  std::map<std::string, std::string> env_;
  std::vector<std::pair<std::string, std::unique_ptr<ChildProcess>>> launchers_;
  std::unique_ptr<Watch> watch_;
};

}  // namespace

TEST_F(Netns, ControllerLinkCutZeroesByTheWatchdogTripsCommandStaleAndStaysLatched) {
  ASSERT_NO_FATAL_FAILURE(start_and_arm(false));
  watch_->mark_fault();
  ASSERT_NO_FATAL_FAILURE(link("ctl", false));
  watch_->mark_fault_done();
  ASSERT_TRUE(wait_until([&] { return watch_->fault_to_zero_ms() >= 0; }, 5s)) << "output never went to zero";
  ASSERT_TRUE(wait_until([&] { return watch_->state_is(msg::SAFETY_STATE_TRIPPED); }, 20s));
  std::this_thread::sleep_for(200ms);
  ASSERT_GE(watch_->fault_to_zero_ms(), 0) << "current applied again after the fault";
  report("controller link down (bridge command watchdog 5 ms)");
  EXPECT_NE(watch_->last().output_gate(), msg::GATE_OPEN);
  EXPECT_TRUE(watch_->latched(msg::TRIP_COMMAND_STALE)) << watch_->status().state_reason();
  // Restored: the trip stays latched and the output at zero until a reset.
  ASSERT_NO_FATAL_FAILURE(link("ctl", true));
  std::this_thread::sleep_for(3s);
  EXPECT_TRUE(watch_->state_is(msg::SAFETY_STATE_TRIPPED));
  EXPECT_EQ(watch_->last().applied_current_a(), 0.0);
  ASSERT_TRUE(wait_until([&] { return operator_cli("reset") == 0; }, 30s));
  ASSERT_TRUE(wait_until([&] { return operator_cli("arm") == 0; }, 30s));
  EXPECT_TRUE(wait_until([&] { return watch_->driving(); }, 20s)) << "drives again after reset and arm";
}

TEST_F(Netns, SupervisorLinkCutZeroesByTheBridgesDeadManAndStaysLatched) {
  ASSERT_NO_FATAL_FAILURE(start_and_arm(false));
  watch_->mark_fault();
  ASSERT_NO_FATAL_FAILURE(link("op", false));
  watch_->mark_fault_done();
  ASSERT_TRUE(wait_until([&] { return watch_->fault_to_zero_ms() >= 0; }, 5s)) << "output never went to zero";
  ASSERT_TRUE(wait_until([&] { return watch_->last().output_gate() == msg::GATE_SUPERVISOR_STALE; }, 5s))
      << "gate " << static_cast<int>(watch_->last().output_gate());
  std::this_thread::sleep_for(200ms);
  ASSERT_GE(watch_->fault_to_zero_ms(), 0) << "current applied again after the fault";
  report("supervisor link down (bridge dead-man 50 ms)");
  // Cut off for ~1.5 s: longer than the supervisor's (widened) 1 s sample staleness, shorter
  // than the 3 s participant lease, so the restored link needs no rediscovery.
  std::this_thread::sleep_for(1200ms);
  ASSERT_NO_FATAL_FAILURE(link("op", true));
  // The supervisor saw no samples while cut off: it tripped, and stays so after the link is back.
  ASSERT_TRUE(wait_until([&] { return watch_->state_is(msg::SAFETY_STATE_TRIPPED); }, 20s))
      << "state " << static_cast<int>(watch_->status().state()) << ": " << watch_->status().state_reason();
  std::this_thread::sleep_for(2s);
  EXPECT_TRUE(watch_->state_is(msg::SAFETY_STATE_TRIPPED)) << "latched until a reset";
  EXPECT_EQ(watch_->last().applied_current_a(), 0.0);
}

TEST_F(Netns, RandomLossOnTheControllersLinkIsCountedAndNoStaleCommandIsApplied) {
  ASSERT_NO_FATAL_FAILURE(start_and_arm(false));
  const msg::BridgeCounters before = watch_->last().counters();
  watch_->reset_counts();
  ASSERT_NO_FATAL_FAILURE(drop_in("ctl", "numgen random mod 100 < 5"));
  std::this_thread::sleep_for(5s);
  const Watch::Counts c = watch_->counts();
  const msg::BridgeCounters after = watch_->last().counters();
  const uint64_t late = after.answers_late() - before.answers_late();
  const uint64_t stale = after.commands_late() - before.commands_late();
  std::printf(
      "[ netns ] 5 %% loss on the controller's link, 5 s: %llu samples, %llu answers late at the bridge, "
      "%llu ticks zeroed for a too old command, %llu commands missing in sequence, %llu applied with current "
      "(%llu of them matched to their command), oldest answered sample applied: %llu ticks, rig %s\n",
      (unsigned long long)c.samples, (unsigned long long)late, (unsigned long long)stale,
      (unsigned long long)c.command_gaps, (unsigned long long)c.applied, (unsigned long long)c.applied_known,
      (unsigned long long)c.max_age, watch_->state_is(msg::SAFETY_STATE_ARMED) ? "ARMED" : "not armed");
  std::fflush(stdout);
  EXPECT_GT(late, 0u) << "lost samples or commands show as late answers";
  EXPECT_GT(c.command_gaps, 0u) << "samples the controller never answered (lost on the way)";
  ASSERT_GT(c.applied_known, 100u) << "the loop kept driving";
  // bridge.yaml max_command_age_samples: 3 (sample k reports what was decided at tick k-1).
  EXPECT_LE(c.max_age, 3u) << "a stale command was applied";
}

TEST_F(Netns, DiscoveryServerWithoutMulticastSurvivesThePrimaryKilledAndRestarted) {
  for (const std::string name : {"rig", "ctl", "op"}) {
    ASSERT_NO_FATAL_FAILURE(drop_in(name, "ip daddr 224.0.0.0/4"));
  }
  ASSERT_NO_FATAL_FAILURE(start_and_arm(true));
  const auto& op = launchers_.front();
  ASSERT_EQ(op.first, "op");
  const pid_t server = started_pid(op.second->output(), "discovery-server-0");
  ASSERT_GT(server, 0) << op.second->output();
  watch_->reset_counts();
  ASSERT_EQ(::kill(server, SIGKILL), 0);
  std::this_thread::sleep_for(3s);
  // The newest sample has current: a single zeroed tick (a late command on a loaded 2-core host)
  // is not what this test is about, so the loop gets a second to show it.
  EXPECT_TRUE(wait_until([&] { return watch_->driving(); }, 1s)) << "the loop goes on without the primary server";
  // The launcher restarts it (restart: always for a discovery server).
  ASSERT_TRUE(wait_until([&] { return started_pid(op.second->output(), "discovery-server-0") != server; }, 20s));
  std::this_thread::sleep_for(2s);
  const Watch::Counts c = watch_->counts();
  std::printf("[ netns ] discovery server 0 killed and restarted: %llu samples, %llu with current, rig %s\n",
              (unsigned long long)c.samples, (unsigned long long)c.applied,
              watch_->state_is(msg::SAFETY_STATE_ARMED) ? "ARMED" : "not armed");
  EXPECT_TRUE(watch_->state_is(msg::SAFETY_STATE_ARMED)) << watch_->status().state_reason();
  EXPECT_TRUE(wait_until([&] { return watch_->driving(); }, 1s));
  // A discovery failure stops the loop (no samples, no commands, a stale trip); a loaded host only
  // zeroes some ticks (late answers): 80-90 % seen under load 25, > 99 % on a quiet host.
  EXPECT_GT(c.applied, c.samples / 2) << "current applied through the server's restart";
}
