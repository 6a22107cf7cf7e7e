// Fault injection with real processes over real DDS: talus-bridge (sim-sea), talus-supervisor,
// a controller (talus-test-controller, or talus-controller where built) and the operator CLIs.
// Every fault must end with zero motor output as the bridge reports it (applied_current_a == 0,
// output_gate != GATE_OPEN), the right latched reason, and recovery only through an explicit
// reset. Timing assertions are only safety bounds with wide margins for a loaded CI machine;
// the reaction time itself is measured by bench/reaction.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <random>
#include <regex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "talus/bus.hpp"
#include "talus/clock.hpp"
#include "talus/safety/ankle.hpp"
#include "talus/safety/names.hpp"
#include "test_config.hpp"

using namespace talus;
using namespace talus::testing;
using namespace std::chrono_literals;
using ::testing::HasSubstr;

namespace {

namespace fs = std::filesystem;

// Test plant: sim-sea "realistic" with the gait disturbance off and no wearer (the orthosis alone:
// the wearer's own gait reaches the -20 deg test limit below in push-off). With the disturbance on, the stance load
// (about -1 kN, thesis Fig. 4.2) back-drives the 186 kg reflected inertia past the back-EMF
// speed, producing generator currents above the 6 A peak limit within the first stance: every
// trial would trip before a fault is injected (docs/safety.md, "Simulation and the limits").
// The ankle limit of the test is -20 deg instead of -25 deg: sim-sea's heel end stop sits at
// -23.1 deg on the 0.086 m lever, so the prototype's -25 deg cannot be reached in simulation.
// The winding starts cold (initial_fraction 0): with the fail-safe 1.0 every fresh supervisor
// would need ~9 s of cooling before the first arm.
// Liveness limits are widened for CI (2 shared cores, several 1 kHz processes per test, other
// jobs): 100 ms gaps were seen there. These tests check reasons, latching and recovery; the
// shipped values are checked by the unit tests (monitor_test, config_and_log_test).
constexpr double kTestAnkleMinDeg = -20.0;
constexpr double kShippedAnkleMinDeg = -25.0;

struct SampleRecord {
  uint64_t seq;
  double applied_a;
  msg::OutputGate gate;
  double heel_m;
  double motor_current_a;
};

struct CliResult {
  int rc;
  std::string out;
};

class SupervisorSystem : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = unique_domain_id();
    tag_ = std::to_string(getpid()) + "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
    for (char& c : tag_) {
      if (c == '/') c = '_';  // parameterised test names
    }
    estop_file_ = "/tmp/talus-sv-estop-" + tag_;
    ::unlink(estop_file_.c_str());
    cfg_dir_ = "/tmp/talus-sv-test-" + tag_;
    ASSERT_NO_FATAL_FAILURE(copy_config(cfg_dir_));
    event_log_ = cfg_dir_ + "/events.jsonl";

    ASSERT_NO_FATAL_FAILURE(replace_in_file(cfg_dir_ + "/bridge.yaml", "hardware_estop_file: \"\"",
                                            "hardware_estop_file: \"" + estop_file_ + "\""));
    ASSERT_NO_FATAL_FAILURE(no_gait_disturbance(cfg_dir_));
    if (!wearer_) {
      ASSERT_NO_FATAL_FAILURE(orthosis_alone(cfg_dir_));
    }
    ASSERT_NO_FATAL_FAILURE(replace_in_file(cfg_dir_ + "/safety.yaml", "ankle_angle_min_deg: -25.0  #",
                                            "ankle_angle_min_deg: " + std::to_string(ankle_min_deg_) + "  #"));
    ASSERT_NO_FATAL_FAILURE(cold_winding(cfg_dir_));
    if (!allowed_origins_.empty()) {
      ASSERT_NO_FATAL_FAILURE(replace_in_file(cfg_dir_ + "/safety.yaml", "  allowed_origins: [this-host]",
                                              "  allowed_origins: " + allowed_origins_));
    }
    ASSERT_NO_FATAL_FAILURE(widen_liveness(cfg_dir_, kSupervisorTestLiveness));
    // The tests' processes talk over UDPv4 only. Fast DDS's shared-memory transport (a) blocks a
    // writer in its port health check when the reader's process is stopped or dead (1 s by
    // default; supervisor stalls up to ~9 s seen after a kill -9), and (b) gives a process
    // started after a kill -9 the dead one's port, which the survivors keep writing into (the
    // restarted process hears nothing). These tests kill and stop processes on purpose; both
    // defects are reported (docs/safety.md, open items) and belong to config/fastdds_profiles.xml.
    ASSERT_NO_FATAL_FAILURE(udp_only(cfg_dir_));

    env_ = test_env(domain_);
    env_["TALUS_CONFIG_DIR"] = cfg_dir_;
    for (const auto& [k, v] : env_) setenv(k.c_str(), v.c_str(), 1);
    // The profiles are loaded once per process: the test itself uses the source tree's copy.
    sys_ = load_system_config(std::string(TALUS_SOURCE_DIR) + "/config/talus.yaml");
    participant_ = std::make_unique<bus::Participant>(sys_, "supervisor-test");
    samples_ = participant_->reader(topics::sensor_sample(msg::DEVICE_LEFT), bus::ReaderRole::Record);
    status_ = participant_->reader(topics::safety_status());
    events_ = participant_->reader(topics::safety_event());
    observer_ = std::thread([this] { observe(); });
  }

  void TearDown() override {
    if (controller_) controller_->signal(SIGCONT);
    for (auto* p : {&controller_, &supervisor_, &bridge_}) {
      if (*p && (*p)->running()) {
        const int rc = (*p)->stop();
        EXPECT_TRUE(rc == 0 || rc == 128 + SIGTERM) << (*p)->output();
      }
    }
    stop_ = true;
    observer_.join();
    if (HasFailure()) dump();
    ::unlink(estop_file_.c_str());
    fs::remove_all(cfg_dir_);
  }

  void dump() {
    for (auto* p : {&bridge_, &supervisor_, &controller_}) {
      if (*p) std::cerr << "---- " << (*p)->output().substr(0, 6000) << "\n";
    }
  }

  // ------------------------------------------------------------ processes

  void start_bridge(std::vector<std::string> extra = {}) {
    std::vector<std::string> argv{bin("talus-bridge"), "--log-level", "info"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    bridge_ = std::make_unique<ChildProcess>(argv, env_);
  }
  void start_supervisor(std::vector<std::string> extra = {}) {
    std::vector<std::string> argv{bin("talus-supervisor"), "--event-log", event_log_, "--log-level", "info"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    supervisor_ = std::make_unique<ChildProcess>(argv, env_);
  }
  void start_controller(const std::string& emit = "normal", std::vector<std::string> extra = {}) {
    std::vector<std::string> argv{bin("talus-test-controller"), "--emit", emit};
    argv.insert(argv.end(), extra.begin(), extra.end());
    controller_ = std::make_unique<ChildProcess>(argv, env_);
  }
  void start_all(const std::string& emit = "normal") {
    start_bridge();
    start_supervisor();
    start_controller(emit);
  }

  // Generous answer timeout for a loaded CI host.
  CliResult cli(const std::string& tool, std::vector<std::string> args = {}) {
    std::vector<std::string> argv{bin("talus-" + tool)};
    if (tool != "status") argv.insert(argv.end(), {"--operator", "tester"});
    if (std::find(args.begin(), args.end(), "--timeout") == args.end() &&
        std::find(args.begin(), args.end(), "--help") == args.end()) {
      argv.insert(argv.end(), {"--timeout", "15"});
    }
    argv.insert(argv.end(), args.begin(), args.end());
    ChildProcess p(argv, env_);
    const int rc = p.wait(30s);
    return {rc, p.output()};
  }

  // ------------------------------------------------------------ observation

  void observe() {
    msg::SensorSample s;
    msg::SafetyStatus st;
    msg::SafetyEvent ev;
    while (!stop_) {
      samples_->wait(5ms);
      std::lock_guard<std::mutex> lock(m_);
      while (samples_->take(s)) {
        last_sample_ = s;
        ++sample_count_;
        recent_.push_back(
            {s.sequence_number(), s.applied_current_a(), s.output_gate(), s.heel_position_m(), s.motor_current_a()});
        if (recent_.size() > 30000) recent_.pop_front();
      }
      while (status_->take(st)) {
        last_status_ = st;
        have_status_ = true;
      }
      while (events_->take(ev)) events_seen_.push_back(ev);
    }
  }

  bool wait_until(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      {
        std::lock_guard<std::mutex> lock(m_);
        if (pred()) return true;
      }
      std::this_thread::sleep_for(10ms);
    }
    std::lock_guard<std::mutex> lock(m_);
    return pred();
  }

  bool wait_state(msg::SafetyState s, std::chrono::milliseconds timeout = 10s) {
    return wait_until([&] { return have_status_ && last_status_.state() == s; }, timeout);
  }

  msg::SafetyStatus status() {
    std::lock_guard<std::mutex> lock(m_);
    return last_status_;
  }
  uint64_t latest_seq() {
    std::lock_guard<std::mutex> lock(m_);
    return last_sample_.sequence_number();
  }

  // Everything up, DISARMED and ready: pre-arm passes.
  void wait_ready() {
    ASSERT_TRUE(wait_until(
        [&] { return have_status_ && last_status_.state() == msg::SAFETY_STATE_DISARMED && last_status_.prearm_ok(); },
        20s))
        << "not ready to arm: " << status().state_reason().c_str();
  }

  // ARM accepted and the bridge applying the controller's non-zero current. A refusal for a
  // passing reason (a loaded host) is retried a few times; every refusal is printed.
  void arm() {
    ASSERT_NO_FATAL_FAILURE(wait_ready());
    CliResult r{};
    for (int attempt = 0; attempt < 4; ++attempt) {
      r = cli("arm", {"--reason", "test"});
      if (r.rc == 0) break;
      std::cerr << "arm refused (attempt " << attempt + 1 << "): " << r.out;
      std::this_thread::sleep_for(500ms);
    }
    ASSERT_EQ(r.rc, 0) << r.out;
    ASSERT_TRUE(wait_until(
        [&] { return last_sample_.output_gate() == msg::GATE_OPEN && last_sample_.applied_current_a() != 0.0; }, 10s))
        << "armed but the bridge does not apply the command: gate " << last_sample_.output_gate() << "; supervisor now "
        << describe(status());
  }

  // After the supervisor left ARMED: the bridge's output goes to zero and stays there. Returns
  // the sequence number the check starts from. The test and the bridge get the supervisor's status
  // independently, so the bridge may still publish a sample or two it computed before the status
  // reached it after the test saw it: the first kInFlight samples are not judged here. How soon the
  // output is zero after a violating sample is its own check (first_zero_after: within 50 samples).
  uint64_t expect_zero_output(const char* what) {
    constexpr uint64_t kInFlight = 5;
    const uint64_t from = latest_seq();
    const bool enough = wait_until([&] { return last_sample_.sequence_number() > from + 300; }, 10s);
    EXPECT_TRUE(enough) << what << ": the bridge stopped publishing";
    std::lock_guard<std::mutex> lock(m_);
    uint64_t open = 0, seen = 0;
    for (const auto& r : recent_) {
      if (r.seq <= from + kInFlight || r.seq > from + 300) continue;
      ++seen;
      if (r.applied_a != 0.0 || r.gate == msg::GATE_OPEN) ++open;
    }
    EXPECT_GT(seen, 100u) << what;
    EXPECT_EQ(open, 0u) << what << ": " << open << " of " << seen << " samples still had motor output";
    EXPECT_EQ(last_sample_.applied_current_a(), 0.0) << what;
    EXPECT_NE(last_sample_.output_gate(), msg::GATE_OPEN) << what;
    return from;
  }

  // First sample at or after `seq` whose output was zero and gate closed.
  std::optional<uint64_t> first_zero_after(uint64_t seq) {
    std::lock_guard<std::mutex> lock(m_);
    for (const auto& r : recent_) {
      if (r.seq > seq && r.applied_a == 0.0 && r.gate != msg::GATE_OPEN) return r.seq;
    }
    return std::nullopt;
  }

  static bool latched(const msg::SafetyStatus& s, msg::TripReason r) {
    for (const auto& t : s.latched_trips()) {
      if (t.reason() == r) return true;
    }
    return false;
  }
  static std::string describe(const msg::SafetyStatus& s) {
    std::string out = std::string(safety::state_name(s.state())) + ": " + s.state_reason().c_str();
    for (const auto& t : s.latched_trips())
      out += std::string("\n  latched ") + safety::reason_name(t.reason()) + ": " + t.detail().c_str();
    for (const auto& t : s.active_trips())
      out += std::string("\n  active ") + safety::reason_name(t.reason()) + ": " + t.detail().c_str();
    return out;
  }

  // Trips with `reason` as the first latched cause; the bridge goes to zero within a generous
  // bound of the violating sample (CI margin: the benchmark measures the real reaction).
  void expect_tripped(msg::SafetyState state, msg::TripReason reason, const char* what) {
    ASSERT_TRUE(wait_state(state)) << what << ": " << describe(status());
    const auto s = status();
    ASSERT_FALSE(s.latched_trips().empty());
    EXPECT_EQ(s.latched_trips()[0].reason(), reason) << describe(s);
    EXPECT_FALSE(s.motion_permitted());
    expect_zero_output(what);
  }

  // After a kill -9 the survivors hold the dead participant until its lease (3 s) ends; nothing
  // new is started before that (with shared memory it would matter, see SetUp).
  static void wait_out_lease() { std::this_thread::sleep_for(3500ms); }

  // A lost controller: COMMAND_STALE latched. It is the first cause unless the bridge itself
  // stalled long enough to make its samples stale first (a DDS writer blocked on the frozen
  // process's shared-memory port, see docs/safety.md, open items): then it follows.
  void expect_controller_lost(const char* what) {
    ASSERT_TRUE(wait_state(msg::SAFETY_STATE_TRIPPED)) << what << ": " << describe(status());
    ASSERT_TRUE(wait_until([&] { return latched(last_status_, msg::TRIP_COMMAND_STALE); }, 10s))
        << what << ": COMMAND_STALE never latched: " << describe(status());
    const auto s = status();
    const auto first = s.latched_trips()[0].reason();
    EXPECT_TRUE(first == msg::TRIP_COMMAND_STALE || first == msg::TRIP_SAMPLE_STALE) << describe(s);
    if (first != msg::TRIP_COMMAND_STALE) {
      std::cerr << "NOTE: the bridge stalled when the controller was lost (first cause " << safety::reason_name(first)
                << "): a DDS writer blocked on the lost process's shared-memory port\n";
    }
    EXPECT_FALSE(s.motion_permitted());
    expect_zero_output(what);
  }

  // Reset refused until `clear` is done, then accepted; arm again, output again.
  void expect_reset_refused(const std::string& because) {
    const auto r = cli("reset");
    EXPECT_EQ(r.rc, 3) << "reset must be refused while the cause persists: " << r.out;
    EXPECT_THAT(r.out, HasSubstr(because));
  }
  // 40 s: an unpowered sim-sea that rests past the -20 deg test limit creeps back at only
  // ~0.08 deg/s, and the reset is rightly refused until then (ControllerLoss keeps the shipped
  // limit for that reason; the margin stays for the rest).
  void reset_until_accepted(std::chrono::milliseconds timeout = 40s) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    CliResult r{};
    while (std::chrono::steady_clock::now() < end) {
      r = cli("reset");
      if (r.rc == 0) break;
      std::this_thread::sleep_for(300ms);
    }
    ASSERT_EQ(r.rc, 0) << r.out << "\n" << describe(status());
    ASSERT_TRUE(wait_state(msg::SAFETY_STATE_DISARMED));
  }
  void recover() {
    ASSERT_NO_FATAL_FAILURE(reset_until_accepted());
    ASSERT_NO_FATAL_FAILURE(arm());
  }

  std::vector<nlohmann::json> event_log() const {
    std::vector<nlohmann::json> out;
    std::ifstream in(event_log_);
    for (std::string l; std::getline(in, l);) out.push_back(nlohmann::json::parse(l));
    return out;
  }

  double ankle_min_deg_ = kTestAnkleMinDeg;  // set before SetUp()
  bool wearer_ = false;                      // set before SetUp(): the subject walks in the orthosis (the demo's world)
  std::string allowed_origins_;              // safety.yaml operator_requests (set before SetUp; empty: shipped)
  int domain_ = 0;
  std::string tag_, estop_file_, cfg_dir_, event_log_;
  std::map<std::string, std::string> env_;
  SystemConfig sys_;
  std::unique_ptr<bus::Participant> participant_;
  std::unique_ptr<bus::Reader<msg::SensorSample>> samples_;
  std::unique_ptr<bus::Reader<msg::SafetyStatus>> status_;
  std::unique_ptr<bus::Reader<msg::SafetyEvent>> events_;
  std::unique_ptr<ChildProcess> bridge_, supervisor_, controller_;
  std::thread observer_;
  std::atomic<bool> stop_{false};
  std::mutex m_;
  msg::SensorSample last_sample_;
  uint64_t sample_count_ = 0;
  msg::SafetyStatus last_status_;
  bool have_status_ = false;
  std::vector<msg::SafetyEvent> events_seen_;
  std::deque<SampleRecord> recent_;
};

}  // namespace

// ---------------------------------------------------------------- arming and the CLI

TEST_F(SupervisorSystem, NothingMovesUntilArmedAndDisarmStops) {
  start_all();
  ASSERT_NO_FATAL_FAILURE(wait_ready());
  // DISARMED: the controller's commands arrive, the bridge applies nothing.
  ASSERT_TRUE(wait_until([&] { return sample_count_ > 300; }, 10s));
  {
    std::lock_guard<std::mutex> lock(m_);
    for (const auto& r : recent_) {
      ASSERT_EQ(r.applied_a, 0.0) << "sample " << r.seq;
      ASSERT_NE(r.gate, msg::GATE_OPEN) << "sample " << r.seq;
    }
  }
  const auto st = cli("status");
  EXPECT_EQ(st.rc, 0) << st.out;
  EXPECT_EQ(st.out.substr(0, st.out.find('\n')), "DISARMED") << "first line is the state name alone";
  ASSERT_NO_FATAL_FAILURE(arm());
  EXPECT_STREQ(status().armed_by().c_str(), "tester");
  EXPECT_EQ(cli("status").out.substr(0, 6), "ARMED\n");
  const auto d = cli("disarm", {"--reason", "end of trial"});
  EXPECT_EQ(d.rc, 0) << d.out;
  ASSERT_TRUE(wait_state(msg::SAFETY_STATE_DISARMED));
  expect_zero_output("after disarm");
}

TEST_F(SupervisorSystem, ArmRefusedWithTheReasonUntilTheControllerIsThere) {
  start_bridge();
  start_supervisor();
  ASSERT_TRUE(wait_state(msg::SAFETY_STATE_DISARMED));
  ASSERT_TRUE(wait_until([&] { return sample_count_ > 200; }, 10s));
  const auto r = cli("arm");
  EXPECT_EQ(r.rc, 3) << r.out;
  EXPECT_THAT(r.out, HasSubstr("pre-arm"));
  EXPECT_THAT(r.out, ::testing::AnyOf(HasSubstr("command"), HasSubstr("controller")));
  start_controller();
  ASSERT_NO_FATAL_FAILURE(arm());
}

TEST_F(SupervisorSystem, CliWithoutSupervisorExitsFourWithinItsTimeout) {
  for (const char* tool : {"arm", "disarm", "reset", "estop", "status"}) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = cli(tool, {"--timeout", "1"});
    EXPECT_EQ(r.rc, 4) << tool << ": " << r.out;
    EXPECT_THAT(r.out, HasSubstr("supervisor")) << tool;
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 20s) << tool;
  }
  for (const char* tool : {"arm", "disarm", "reset", "estop", "status"}) {
    const auto h = cli(tool, {"--help"});
    EXPECT_EQ(h.rc, 0) << tool;
    EXPECT_THAT(h.out, HasSubstr("Exit codes")) << tool;
  }
  EXPECT_EQ(cli("arm", {"--no-such-flag"}).rc, 109) << "CLI11 usage error";
}

// ---------------------------------------------------------------- e-stops

TEST_F(SupervisorSystem, OperatorEstopMidTrialLatchesUntilReset) {
  start_all();
  ASSERT_NO_FATAL_FAILURE(arm());
  const auto e = cli("estop", {"--reason", "subject asked to stop"});
  EXPECT_EQ(e.rc, 0) << e.out;
  ASSERT_NO_FATAL_FAILURE(expect_tripped(msg::SAFETY_STATE_ESTOPPED, msg::TRIP_OPERATOR_ESTOP, "operator e-stop"));
  EXPECT_THAT(std::string(status().latched_trips()[0].detail().c_str()), HasSubstr("tester"));
  EXPECT_THAT(std::string(status().latched_trips()[0].detail().c_str()), HasSubstr("subject asked to stop"));
  const auto a = cli("arm");
  EXPECT_EQ(a.rc, 3) << a.out;
  EXPECT_THAT(a.out, HasSubstr("reset first"));
  ASSERT_NO_FATAL_FAILURE(recover());
}

TEST_F(SupervisorSystem, HardwareEstopResetRefusedWhileHeld) {
  start_all();
  ASSERT_NO_FATAL_FAILURE(arm());
  std::ofstream(estop_file_) << "pressed";
  ASSERT_NO_FATAL_FAILURE(expect_tripped(msg::SAFETY_STATE_ESTOPPED, msg::TRIP_HARDWARE_ESTOP, "hardware e-stop"));
  EXPECT_EQ(first_zero_after(0).has_value(), true);
  expect_reset_refused("hardware e-stop active");
  ::unlink(estop_file_.c_str());
  ASSERT_NO_FATAL_FAILURE(recover());
}

// ---------------------------------------------------------------- controller faults

TEST_F(SupervisorSystem, ControllerEmittingNanTrips) {
  start_all("nan");
  ASSERT_NO_FATAL_FAILURE(arm());
  controller_->signal(SIGUSR1);
  ASSERT_NO_FATAL_FAILURE(expect_tripped(msg::SAFETY_STATE_TRIPPED, msg::TRIP_NON_FINITE, "NaN command"));
  expect_reset_refused("not finite");
  controller_->signal(SIGUSR2);
  ASSERT_NO_FATAL_FAILURE(recover());
}

TEST_F(SupervisorSystem, ControllerEmittingOverLimitCurrentTrips) {
  start_all("overcurrent");
  ASSERT_NO_FATAL_FAILURE(arm());
  controller_->signal(SIGUSR1);
  ASSERT_NO_FATAL_FAILURE(expect_tripped(msg::SAFETY_STATE_TRIPPED, msg::TRIP_COMMANDED_CURRENT, "8 A command"));
  const auto t = status().latched_trips()[0];
  EXPECT_DOUBLE_EQ(t.value(), 8.0);
  EXPECT_DOUBLE_EQ(t.limit(), 5.0);
  EXPECT_GT(t.sample_sequence_number(), 0u);
  expect_reset_refused("commanded current");
  controller_->signal(SIGUSR2);
  ASSERT_NO_FATAL_FAILURE(recover());
}

TEST_F(SupervisorSystem, AnkleDrivenPastItsLimitTrips) {
  start_all("push-ankle");
  ASSERT_NO_FATAL_FAILURE(arm());
  controller_->signal(SIGUSR1);
  ASSERT_NO_FATAL_FAILURE(expect_tripped(msg::SAFETY_STATE_TRIPPED, msg::TRIP_ANKLE_ANGLE, "ankle past its limit"));
  const auto t = status().latched_trips()[0];
  EXPECT_NEAR(t.limit(), kTestAnkleMinDeg * M_PI / 180, 1e-9);
  EXPECT_LT(t.value(), t.limit());
  // The trip names a sample that shows the violation (in real time the supervisor judges the
  // newest sample it has; "the first violating sample" is checked in lockstep below), and the
  // output is zero soon after it.
  const uint64_t k = t.sample_sequence_number();
  {
    std::lock_guard<std::mutex> lock(m_);
    bool found = false;
    for (const auto& r : recent_) {
      if (r.seq != k) continue;
      found = true;
      EXPECT_NEAR(safety::ankle_angle_from_heel_position_rad(r.heel_m), t.value(), 1e-12);
    }
    EXPECT_TRUE(found) << "violating sample " << k << " not observed";
  }
  const auto z = first_zero_after(k);
  ASSERT_TRUE(z.has_value());
  EXPECT_LE(*z - k, 50u) << "safety bound with CI margin (the benchmark measures the reaction)";
  // Latched: no arming without a reset.
  const auto a = cli("arm");
  EXPECT_EQ(a.rc, 3) << a.out;
  EXPECT_THAT(a.out, HasSubstr("reset first"));
  // While the heel rests beyond the limit, reset refuses. The unpowered plant may swing back
  // during the CLI's ~1 s round trip, so the verdict is judged against the samples the test saw
  // while the request was in flight (and 50 ms before, the supervisor's view may lead the test's):
  // an accepted reset needs one of them within the limit, a
  // refused one must name the ankle angle.
  const uint64_t before = latest_seq();
  const auto r = cli("reset");
  const uint64_t after = latest_seq();
  double best = -1e9;  // the ankle angle closest to (or past) the limit, rad
  {
    std::lock_guard<std::mutex> lock(m_);
    for (const auto& s : recent_) {
      if (s.seq + 50 >= before && s.seq <= after)
        best = std::max(best, safety::ankle_angle_from_heel_position_rad(s.heel_m));
    }
  }
  if (r.rc == 0) {
    EXPECT_GE(best, t.limit()) << "reset accepted although every sample during it was past the limit: " << r.out;
  } else {
    EXPECT_EQ(r.rc, 3) << r.out;
    EXPECT_THAT(r.out, HasSubstr("ankle angle"));
  }
  // A fresh simulated orthosis at rest (the foot put back) clears it.
  ASSERT_EQ(bridge_->stop(), 0);
  controller_->signal(SIGUSR2);
  start_bridge();
  ASSERT_NO_FATAL_FAILURE(recover());
}

// ---------------------------------------------------------------- lost and frozen processes

class ControllerLoss : public SupervisorSystem, public ::testing::WithParamInterface<std::string> {
 protected:
  void start_named_controller() {
    if (GetParam() == "talus-test-controller") {
      start_controller();
    } else {
      controller_ = std::make_unique<ChildProcess>(std::vector<std::string>{bin("talus-controller")}, env_);
    }
  }
  // The shipped -25 deg limit, which sim-sea cannot reach (heel end stop at -23.1 deg). Once the
  // controller is gone the bridge's 5 ms watchdog zeroes the output and the unpowered ankle
  // swings freely: released from a dorsiflexed, spring-loaded pose (the real law tracks up to
  // +13 deg) it passed the -20 deg test limit before the 400 ms staleness fired (CI), then rested
  // on the end stop and crept back at ~0.08 deg/s (one recovery took 48 s). Here the loss itself
  // must be the only cause.
  void SetUp() override {
    if (GetParam() == "talus-controller" && !fs::exists(bin("talus-controller"))) {
      GTEST_SKIP() << "bin/talus-controller is not built";
    }
    ankle_min_deg_ = kShippedAnkleMinDeg;
    SupervisorSystem::SetUp();
  }
};

TEST_P(ControllerLoss, KilledControllerTrips) {
  start_bridge();
  start_supervisor();
  start_named_controller();
  ASSERT_NO_FATAL_FAILURE(arm());
  controller_->signal(SIGKILL);
  EXPECT_EQ(controller_->wait(5s), 128 + SIGKILL);
  ASSERT_NO_FATAL_FAILURE(expect_controller_lost("controller killed"));
  wait_out_lease();
  // The bridge's own watchdog says the same.
  EXPECT_NE(status().latched_trips().size(), 0u);
  expect_reset_refused("command");
  start_named_controller();
  ASSERT_NO_FATAL_FAILURE(recover());
}

TEST_P(ControllerLoss, FrozenControllerTrips) {
  start_bridge();
  start_supervisor();
  start_named_controller();
  ASSERT_NO_FATAL_FAILURE(arm());
  controller_->signal(SIGSTOP);
  ASSERT_NO_FATAL_FAILURE(expect_controller_lost("controller frozen"));
  expect_reset_refused("command");
  controller_->signal(SIGCONT);
  ASSERT_NO_FATAL_FAILURE(recover());
}

INSTANTIATE_TEST_SUITE_P(Controllers, ControllerLoss, ::testing::Values("talus-test-controller", "talus-controller"),
                         [](const auto& info) {
                           return info.param == "talus-controller" ? std::string("Real") : std::string("Test");
                         });

// Two controllers for one device (a second one started by mistake) interleave their commands
// at the bridge: the supervisor trips on the second publisher, and arming stays refused until
// only one is left.
TEST_F(SupervisorSystem, ASecondControllerForTheDeviceTripsUntilItIsGone) {
  start_all();
  ASSERT_NO_FATAL_FAILURE(arm());
  ChildProcess second({bin("talus-test-controller"), "--emit", "normal"}, env_);
  ASSERT_NO_FATAL_FAILURE(
      expect_tripped(msg::SAFETY_STATE_TRIPPED, msg::TRIP_DUPLICATE_PUBLISHER, "second controller"));
  EXPECT_THAT(status().latched_trips()[0].detail().to_string(), HasSubstr("2 publishers of left commands"));
  expect_reset_refused("a second controller");
  const int rc = second.stop();
  EXPECT_TRUE(rc == 0 || rc == 128 + SIGTERM) << second.output();
  ASSERT_NO_FATAL_FAILURE(recover());
}

TEST_F(SupervisorSystem, KilledSupervisorStopsTheBridgeAndRestartsLatched) {
  start_all();
  ASSERT_NO_FATAL_FAILURE(arm());
  const auto killed = std::chrono::steady_clock::now();
  supervisor_->signal(SIGKILL);
  EXPECT_EQ(supervisor_->wait(5s), 128 + SIGKILL);
  // The bridge's dead-man: no fresh SafetyStatus within 50 ms (bound here with a CI margin x10).
  ASSERT_TRUE(wait_until([&] { return last_sample_.output_gate() == msg::GATE_SUPERVISOR_STALE; }, 5s));
  EXPECT_LT(std::chrono::steady_clock::now() - killed, 500ms) << "dead-man far slower than its 50 ms";
  expect_zero_output("supervisor killed");
  // A restarted supervisor reads its event log: it died ARMED, so it comes back latched.
  {
    std::lock_guard<std::mutex> lock(m_);
    have_status_ = false;
  }
  start_supervisor();
  ASSERT_TRUE(wait_state(msg::SAFETY_STATE_ESTOPPED)) << describe(status());
  EXPECT_TRUE(latched(status(), msg::TRIP_SUPERVISOR_LOST)) << describe(status());
  expect_zero_output("supervisor restarted latched");
  const auto a = cli("arm");
  EXPECT_EQ(a.rc, 3) << a.out;
  ASSERT_NO_FATAL_FAILURE(recover());
}

TEST_F(SupervisorSystem, KilledBridgeTripsAndARestartedBridgeStartsAtZero) {
  start_all();
  ASSERT_NO_FATAL_FAILURE(arm());
  bridge_->signal(SIGKILL);
  EXPECT_EQ(bridge_->wait(5s), 128 + SIGKILL);
  ASSERT_TRUE(wait_state(msg::SAFETY_STATE_TRIPPED)) << describe(status());
  wait_out_lease();
  EXPECT_EQ(status().latched_trips()[0].reason(), msg::TRIP_SAMPLE_STALE) << describe(status());
  expect_reset_refused("sample");
  // The new bridge's first samples already show zero output: the supervisor is latched.
  const uint64_t before = sample_count_;
  start_bridge();
  ASSERT_TRUE(wait_until([&] { return sample_count_ > before + 300; }, 10s));
  {
    std::lock_guard<std::mutex> lock(m_);
    uint64_t checked = 0;
    for (auto it = recent_.rbegin(); it != recent_.rend() && checked < 300; ++it, ++checked) {
      EXPECT_EQ(it->applied_a, 0.0) << "restarted bridge, sample " << it->seq;
      EXPECT_NE(it->gate, msg::GATE_OPEN);
    }
  }
  ASSERT_NO_FATAL_FAILURE(recover());
}

// ---------------------------------------------------------------- records

TEST_F(SupervisorSystem, EveryTransitionIsOnDiskBeforeItIsAcknowledged) {
  start_all();
  ASSERT_NO_FATAL_FAILURE(arm());
  // The CLI has exited with "accepted": the ARM record must be in the file already.
  auto log = event_log();
  ASSERT_FALSE(log.empty());
  const auto& armed = log.back();
  EXPECT_EQ(armed.at("kind"), "transition");
  EXPECT_EQ(armed.at("state"), "ARMED");
  EXPECT_EQ(armed.at("transition").at("from"), "DISARMED");
  EXPECT_EQ(armed.at("request").at("operator"), "tester");
  EXPECT_EQ(armed.at("request").at("command"), "ARM");
  ASSERT_EQ(cli("estop", {"--reason", "log test"}).rc, 0);
  log = event_log();
  bool estop_logged = false;
  for (const auto& r : log) {
    if (r.at("kind") == "transition" && r.at("transition").at("to") == "ESTOPPED") {
      estop_logged = true;
      EXPECT_EQ(r.at("transition").at("cause").at("reason"), "OPERATOR_ESTOP");
      EXPECT_EQ(r.at("latched").size(), 1u);
    }
  }
  EXPECT_TRUE(estop_logged);
  // Refused requests are recorded too (who tried what).
  EXPECT_EQ(cli("arm").rc, 3);
  EXPECT_EQ(event_log().back().at("kind"), "request");
  EXPECT_EQ(event_log().back().at("accepted"), false);
  // And each transition was published as a SafetyEvent (what the recorder keeps).
  ASSERT_TRUE(wait_until([&] { return events_seen_.size() >= 3; }, 5s));
  std::lock_guard<std::mutex> lock(m_);
  std::vector<std::string> seen;
  for (const auto& e : events_seen_)
    seen.push_back(std::string(safety::state_name(e.from_state())) + ">" + safety::state_name(e.to_state()));
  EXPECT_THAT(seen, ::testing::IsSupersetOf({"BOOT>DISARMED", "DISARMED>ARMED", "ARMED>ESTOPPED"}));
}

TEST_F(SupervisorSystem, EventLogWriteFailureBlocksArming) {
  start_bridge();
  start_controller();
  event_log_ = "/dev/full";
  start_supervisor();
  ASSERT_TRUE(wait_state(msg::SAFETY_STATE_DISARMED));
  ASSERT_TRUE(wait_until(
      [&] {
        return !last_status_.active_trips().empty() &&
               last_status_.active_trips()[0].reason() != msg::TRIP_SAMPLE_STALE;
      },
      10s));
  const auto r = cli("arm");
  EXPECT_EQ(r.rc, 3) << r.out;
  EXPECT_THAT(r.out, HasSubstr("event log"));
  EXPECT_THAT(r.out, HasSubstr("No space left on device"));
  event_log_ = cfg_dir_ + "/events.jsonl";  // TearDown must not read /dev/full
}

TEST_F(SupervisorSystem, StatusAtLeast100HzAndNotEchoedForEverySteadySample) {
  start_supervisor();
  ASSERT_TRUE(wait_state(msg::SAFETY_STATE_DISARMED));
  // No bridge: only the periodic tick publishes. Count over 2 s (tick 200 Hz; assert >= 100 Hz).
  bus::Participant counter(sys_, "status-counter");
  auto reader = counter.reader(topics::safety_status());
  msg::SafetyStatus s;
  uint64_t first = 0, last = 0;
  auto count_for = [&](std::chrono::milliseconds window) {
    first = last = 0;
    const auto end = std::chrono::steady_clock::now() + window;
    while (std::chrono::steady_clock::now() < end) {
      reader->wait(20ms);
      while (reader->take(s)) {
        if (!first) first = s.sequence_number();
        last = s.sequence_number();
      }
    }
    return last - first;
  };
  EXPECT_GE(count_for(2s), 200u) << "SafetyStatus must be published at >= 100 Hz";
  // With a periodic bridge every sample is judged (the verdict names it, close behind the
  // newest), but a verdict that changes nothing waits for the next tick (safety::StatusPacer):
  // far fewer statuses than samples. Echoing every sample gave more statuses than samples.
  start_bridge();
  ASSERT_TRUE(
      wait_until([&] { return sample_count_ > 500 && last_status_.evaluated_sample_sequence_number()[0] > 400; }, 10s));
  const uint64_t samples_before = latest_seq();
  const uint64_t statuses = count_for(2s);
  const uint64_t samples = latest_seq() - samples_before;
  EXPECT_GE(samples, 500u) << "the bridge must tick";
  EXPECT_LE(statuses * 2, samples) << statuses << " statuses for " << samples << " samples";
  EXPECT_GE(statuses, 200u);
  const auto st = status();
  EXPECT_LE(latest_seq() - std::min(latest_seq(), st.evaluated_sample_sequence_number()[0]), 50u);
  EXPECT_EQ(st.evaluated_sample_sequence_number()[1], 0u) << "no right device";
}

// ---------------------------------------------------------------- lockstep: deterministic reaction

// In lockstep the bridge applies the command for sample k only after the supervisor's verdict
// on k (SafetyStatus.evaluated_sample_sequence_number): the first sample beyond a limit is
// followed by zero output on the very next sample, whatever the machine's load.
TEST_F(SupervisorSystem, LockstepZeroesOutputOnTheSampleAfterTheViolation) {
  start_bridge({"--lockstep"});
  start_supervisor();
  // The controller answers at once, so the command usually arrives before the verdict: the
  // bridge must then wait on the safety-status reader (a wait on commands only stalls 50 ms).
  start_controller("push-ankle");
  ASSERT_NO_FATAL_FAILURE(arm());
  controller_->signal(SIGUSR1);
  ASSERT_TRUE(wait_state(msg::SAFETY_STATE_TRIPPED, 20s)) << describe(status());
  const auto t = status().latched_trips()[0];
  ASSERT_EQ(t.reason(), msg::TRIP_ANKLE_ANGLE) << describe(status());
  const uint64_t k = t.sample_sequence_number();
  ASSERT_TRUE(wait_until([&] { return last_sample_.sequence_number() > k + 20; }, 20s));
  std::lock_guard<std::mutex> lock(m_);
  std::map<uint64_t, SampleRecord> by_seq;
  for (const auto& r : recent_) by_seq[r.seq] = r;
  ASSERT_TRUE(by_seq.count(k) && by_seq.count(k + 1) && by_seq.count(k - 1))
      << "samples around " << k << " not observed";
  EXPECT_GE(safety::ankle_angle_from_heel_position_rad(by_seq[k - 1].heel_m), t.limit()) << "k is the first violation";
  EXPECT_LT(safety::ankle_angle_from_heel_position_rad(by_seq[k].heel_m), t.limit());
  EXPECT_NE(by_seq[k].applied_a, 0.0) << "still driving over the interval that ended at k";
  EXPECT_EQ(by_seq[k + 1].applied_a, 0.0) << "zero output over the interval after k";
  EXPECT_EQ(by_seq[k + 1].gate, msg::GATE_NOT_ARMED);
  for (uint64_t j = k + 1; j <= k + 20; ++j) {
    if (by_seq.count(j)) {
      EXPECT_EQ(by_seq[j].applied_a, 0.0) << j;
    }
  }
}

// ---------------------------------------------------------------- rogue peers (security off)

namespace {

// A peer on the domain that is not the supervisor nor the controller, built from the contracts
// alone: it publishes SafetyStatus = ARMED and answers every sample with 1.2345 A, at 1 kHz.
class RoguePeer {
 public:
  static constexpr double kAmps = 1.2345;
  explicit RoguePeer(const SystemConfig& sys)
      : participant_(sys, "rogue-peer"),
        status_(participant_.writer(topics::safety_status())),
        commands_(participant_.writer(topics::actuator_command(msg::DEVICE_LEFT))),
        samples_(participant_.reader(topics::sensor_sample(msg::DEVICE_LEFT))),
        thread_([this] { run(); }) {}
  ~RoguePeer() {
    stop_ = true;
    thread_.join();
  }
  uint64_t forged() const { return forged_; }

 private:
  void run() {
    msg::SafetyStatus st;
    st.state(msg::SAFETY_STATE_ARMED);
    st.motion_permitted(true);
    msg::SensorSample s;
    msg::ActuatorCommand c;
    while (!stop_) {
      st.publish_time_ns(realtime_ns());
      status_->write(st);
      ++forged_;
      samples_->wait(1ms);
      while (samples_->take(s)) {
        c.device_id(msg::DEVICE_LEFT);
        c.sequence_number(s.sequence_number());
        c.sample_sequence_number(s.sequence_number());
        c.mode(msg::MODE_TRACKING);
        c.motor_current_a(kAmps);
        commands_->write(c);
      }
    }
  }
  bus::Participant participant_;
  std::unique_ptr<bus::Writer<msg::SafetyStatus>> status_;
  std::unique_ptr<bus::Writer<msg::ActuatorCommand>> commands_;
  std::unique_ptr<bus::Reader<msg::SensorSample>> samples_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> forged_{0};
  std::thread thread_;
};

}  // namespace

// The bridge believes only the one SafetyStatus writer it has matched: while a rogue one is
// there the output is zero (GATE_SUPERVISOR_CONFLICT), and the supervisor reports it
// (DUPLICATE_PUBLISHER), whether the system was disarmed or armed. The rogue's 1.2345 A is never
// applied.
TEST_F(SupervisorSystem, AForgedSafetyStatusNeverMovesTheOrthosis) {
  start_all();
  ASSERT_NO_FATAL_FAILURE(wait_ready());
  auto rogue_applied = [&](uint64_t from) {
    std::lock_guard<std::mutex> lock(m_);
    uint64_t n = 0;
    for (const auto& r : recent_) n += r.seq > from && r.applied_a != 0.0;
    return n;
  };
  // Disarmed: the forged ARMED opens nothing.
  uint64_t from = latest_seq();
  {
    RoguePeer rogue(sys_);
    ASSERT_TRUE(wait_until([&] { return last_sample_.output_gate() == msg::GATE_SUPERVISOR_CONFLICT; }, 10s))
        << "gate " << last_sample_.output_gate();
    ASSERT_TRUE(wait_until(
        [&] {
          for (const auto& t : last_status_.active_trips()) {
            if (t.reason() == msg::TRIP_DUPLICATE_PUBLISHER &&
                t.detail().to_string().find("SafetyStatus") != std::string::npos)
              return true;
          }
          return false;
        },
        10s))
        << describe(status());
    const uint64_t at = latest_seq();
    ASSERT_TRUE(wait_until([&] { return last_sample_.sequence_number() > at + 1000; }, 20s));
    EXPECT_GT(rogue.forged(), 500u);
    // (This test's own status reader hears the rogue's ARMED too; the supervisor's answer counts.)
    EXPECT_EQ(cli("arm").rc, 3) << "arming refused while a forged status is on the domain";
    std::lock_guard<std::mutex> lock(m_);
    EXPECT_GT(last_sample_.counters().conflict_zeroed_ticks(), 500u);
  }
  EXPECT_EQ(rogue_applied(from), 0u) << "the bridge applied current while disarmed";

  // The rogue left (its writer unmatched at once): arming works and follows the real controller.
  ASSERT_NO_FATAL_FAILURE(arm());
  EXPECT_NE(last_sample_.applied_current_a(), RoguePeer::kAmps);

  // Armed: the rogue's arrival zeroes the output and trips the supervisor.
  from = latest_seq();
  {
    RoguePeer rogue(sys_);
    ASSERT_NO_FATAL_FAILURE(expect_tripped(msg::SAFETY_STATE_TRIPPED, msg::TRIP_DUPLICATE_PUBLISHER, "rogue peer"));
    std::lock_guard<std::mutex> lock(m_);
    for (const auto& r : recent_) {
      if (r.seq > from) {
        ASSERT_NE(r.applied_a, RoguePeer::kAmps) << "sample " << r.seq << ": the rogue's current was applied";
      }
    }
  }
  ASSERT_NO_FATAL_FAILURE(recover());
}

// ---------------------------------------------------------------- request origins (issue 17)

namespace {
class ForeignOrigins : public SupervisorSystem {
 protected:
  void SetUp() override {
    allowed_origins_ = "[192.0.2.0/24]";  // TEST-NET-1: never this machine
    SupervisorSystem::SetUp();
  }
};
}  // namespace

// Operator requests from a machine the config does not list: ARM and RESET are refused with
// the origin and the rule named, and the refusal is in the event log; ESTOP and DISARM make
// things safer and are accepted from anyone.
TEST_F(ForeignOrigins, ArmAndResetAreRefusedEstopIsNot) {
  start_all();
  ASSERT_NO_FATAL_FAILURE(wait_ready());
  const auto a = cli("arm", {"--reason", "from the wrong machine"});
  EXPECT_EQ(a.rc, 3) << a.out;
  EXPECT_THAT(a.out, HasSubstr("ARM refused: origin "));
  EXPECT_THAT(a.out, HasSubstr("not in allowed_origins [192.0.2.0/24]"));
  EXPECT_EQ(status().state(), msg::SAFETY_STATE_DISARMED);
  expect_zero_output("after a refused arm");
  const auto e = cli("estop", {"--reason", "anyone may stop"});
  EXPECT_EQ(e.rc, 0) << e.out;
  ASSERT_TRUE(wait_state(msg::SAFETY_STATE_ESTOPPED));
  const auto r = cli("reset");
  EXPECT_EQ(r.rc, 3) << r.out;
  EXPECT_THAT(r.out, HasSubstr("RESET refused: origin "));
  EXPECT_EQ(status().state(), msg::SAFETY_STATE_ESTOPPED);
  const std::string log = read_text(event_log_);
  EXPECT_THAT(log, HasSubstr("not in allowed_origins [192.0.2.0/24]"));
  EXPECT_THAT(log, HasSubstr("from the wrong machine")) << "the refused request is logged with its reason";
}

// ---------------------------------------------------------------- arming at any moment (issue 12)

namespace {
class RepeatedArming : public SupervisorSystem {
 protected:
  void SetUp() override {
    ankle_min_deg_ = kShippedAnkleMinDeg;  // the unpowered ankle must not rest past the limit between arms
    wearer_ = true;                        // the demo's world: what the laws learn over strides is at stake
    SupervisorSystem::SetUp();
  }
};
}  // namespace

// The real talus-controller (shipped adaptive law) armed 20 times at random moments over real
// DDS, disarmed in between so the unpowered plant moves on its own: no law fault, the current
// command never steps by more than the configured slew and ramps in after each arming, and the
// second stride after arming tracks as well as a long armed stretch does.
TEST_F(RepeatedArming, TwentyArmingsAtRandomMomentsOverDds) {
  start_bridge();
  start_supervisor();
  controller_ = std::make_unique<ChildProcess>(std::vector<std::string>{bin("talus-controller")}, env_);
  auto states = participant_->reader(topics::controller_state(msg::DEVICE_LEFT), bus::ReaderRole::Record);
  const double slew_step_a = 5000.0 * 1e-3, ramp_s = 0.1, limit_a = 5.0;  // config/controller.yaml output:, actuator:
  msg::ControllerState st;
  double prev_i = 0.0;
  bool tracking = false, arm_seen = false;
  // This reader may miss a state on a loaded host: steps are compared between consecutive
  // answers only and time since arming counts controller steps (sequence numbers).
  uint64_t prev_seq = 0, arm_seq = 0, faults = 0, steps_over = 0, ramp_over = 0, states_seen = 0, gaps = 0;
  double sum_sq = 0.0;
  uint64_t n_sq = 0;
  std::string over_text;
  auto drain = [&](double from_s, double to_s) {  // window of seconds since arming for the RMS
    while (states->take(st)) {
      ++states_seen;
      if (st.mode() == msg::MODE_FAULT) ++faults;
      const bool now_tracking = st.mode() == msg::MODE_TRACKING;
      const bool consecutive = prev_seq != 0 && st.sequence_number() == prev_seq + 1;
      if (prev_seq != 0 && !consecutive) ++gaps;
      if (now_tracking && !tracking) {
        arm_seq = st.sequence_number() - 1;
        arm_seen = consecutive;  // else the first armed answers were missed: no ramp check
      }
      if (now_tracking) {
        const double i = st.current_command_a(), t = static_cast<double>(st.sequence_number() - arm_seq) * 1e-3;
        if (consecutive && std::fabs(i - prev_i) > slew_step_a + 1e-9 && ++steps_over <= 5) {
          over_text += " state " + std::to_string(st.sequence_number()) + ": " + std::to_string(prev_i) + " -> " +
                       std::to_string(i) + " A at t=" + std::to_string(t) + " s;";
        }
        if (arm_seen && t <= ramp_s && std::fabs(i) > limit_a * t / ramp_s + 1e-9) ++ramp_over;
        if (t > from_s && t <= to_s && std::isfinite(st.error())) {
          sum_sq += st.error() * st.error();
          ++n_sq;
        }
      }
      prev_i = now_tracking ? st.current_command_a() : 0.0;
      prev_seq = st.sequence_number();
      tracking = now_tracking;
    }
  };
  auto rms = [&] {
    const double r = n_sq ? std::sqrt(sum_sq / static_cast<double>(n_sq)) : NAN;
    sum_sq = 0;
    n_sq = 0;
    return r;
  };
  auto run_for = [&](std::chrono::milliseconds d, double from_s, double to_s) {
    const auto end = std::chrono::steady_clock::now() + d;
    while (std::chrono::steady_clock::now() < end) {
      states->wait(20ms);
      drain(from_s, to_s);
    }
  };
  // A long armed stretch: what "converged" looks like on this plant over DDS (the wearer's strides
  // from rest, and what the law learns over them, settle over ~10 strides; the last 4 s are judged).
  ASSERT_NO_FATAL_FAILURE(arm());
  run_for(16s, 12.0, 16.0);
  const double steady = rms();
  ASSERT_TRUE(std::isfinite(steady)) << states_seen << " states seen; mode " << st.mode();
  const double stride_s = st.stride_period_s();  // the reference's estimate of the wearer's stride
  ASSERT_GT(stride_s, 0.5);
  ASSERT_LT(stride_s, 2.0);
  // Ticks the bridge zeroed because the newest command was too old (its own counters): a loaded
  // host, not the law. An arming whose first two strides lost more than 10 of them (0.3 %) is reported,
  // not judged; at least 10 of the 20 must be judged.
  auto stale_zeroed = [&] {
    std::lock_guard<std::mutex> lock(m_);
    return uint64_t{last_sample_.counters().watchdog_zeroed_ticks()} + last_sample_.counters().commands_late();
  };
  constexpr uint64_t kHostDisturbedTicks = 10;
  std::mt19937 rng(12);
  std::uniform_int_distribution<int> idle_ms(300, 1500);
  std::vector<double> second;
  std::vector<uint64_t> zeroed;
  for (int k = 0; k < 20; ++k) {
    ASSERT_EQ(cli("disarm").rc, 0);
    run_for(std::chrono::milliseconds(idle_ms(rng)), 1e9, 1e9);
    ASSERT_NO_FATAL_FAILURE(arm());
    const uint64_t zeroed_before = stale_zeroed();
    run_for(std::chrono::milliseconds(static_cast<int>(1e3 * (2.0 * stride_s + 0.2))), stride_s, 2.0 * stride_s);
    second.push_back(rms());
    zeroed.push_back(stale_zeroed() - zeroed_before);
  }
  std::string list;
  int worse = 0, judged = 0;
  for (size_t k = 0; k < second.size(); ++k) {
    const bool disturbed = zeroed[k] > kHostDisturbedTicks;
    list += " " + std::to_string(second[k] * 1e3).substr(0, 5) +
            (disturbed ? "(host: " + std::to_string(zeroed[k]) + " stale ticks)" : "");
    if (disturbed) continue;
    ++judged;
    worse += !(second[k] <= 1.5 * steady);
  }
  std::cout << "steady heel error RMS " << steady * 1e3 << " mm; second stride after each of 20 armings [mm]:" << list
            << "; " << judged << " judged; " << states_seen << " controller states, " << gaps
            << " gaps in this reader\n";
  EXPECT_EQ(faults, 0u);
  EXPECT_EQ(steps_over, 0u) << "current steps beyond the slew:" << over_text;
  EXPECT_EQ(ramp_over, 0u) << "current outside the arming ramp";
  EXPECT_GE(judged, 10) << "too many armings disturbed by stale commands:" << list;
  EXPECT_EQ(worse, 0) << "tracking had not converged one stride after arming:" << list;
}
