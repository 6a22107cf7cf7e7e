// DDS Security against rogue peers, with real talus-bridge, talus-supervisor and a controller
// over real DDS, all secured with a PKI that talus-security init makes for the test. Each rogue
// publishes ActuatorCommand (1.2345 A answering every sample it hears, or blind), SafetyStatus
// = ARMED and OperatorRequest ARM at 1 kHz, while the system is disarmed and while it is armed:
//   unauthenticated      security off: discovery is protected, it never matches anyone
//   stolen recorder      a real lab certificate and key, but permissions signed by its own CA
//                        granting everything: the lab's processes refuse its permissions
//   controller-right     the lab's real right-side controller identity used for the left device:
//                        Fast DDS refuses the writers locally (its permissions name talus/right/
//                        only); with forged permissions granting the left topics it is refused
//                        by everyone else as above
// The bridge never applies the rogue's current, the supervisor's state is never forged, the
// rogue's writers never match, and every remote attempt is in the processes' logs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include <fastdds/dds/log/Log.hpp>

#include "child_process.hpp"
#include "documents.hpp"
#include "talus/bus.hpp"
#include "talus/clock.hpp"
#include "talus/security_policy.hpp"
#include "test_config.hpp"

using namespace talus;
using namespace talus::testing;
using namespace std::chrono_literals;
using ::testing::HasSubstr;

namespace {

namespace fs = std::filesystem;
constexpr double kAmps = 1.2345;

// The rogues' own Fast DDS logs every refused writer and permissions file as an error, hundreds
// of lines that would bury a failure's message; this test counts them instead.
class CountingLogConsumer : public eprosima::fastdds::dds::LogConsumer {
 public:
  void Consume(const eprosima::fastdds::dds::Log::Entry&) override { ++count; }
  static inline std::atomic<uint64_t> count{0};
};

std::string tail(const std::string& s, std::size_t n) { return s.size() <= n ? s : "[...]" + s.substr(s.size() - n); }

int run(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env = {}) {
  ChildProcess p(argv, env);
  const int rc = p.wait(60s);
  if (rc != 0) std::cerr << argv[0] << " failed:\n" << p.output();
  return rc;
}

// A rogue peer. Writers its own Fast DDS refuses to create are counted in refused_locally().
class RoguePeer {
 public:
  RoguePeer(const SystemConfig& sys, const std::string& name) : participant_(sys, name) {
    try_make(status_, topics::safety_status());
    try_make(commands_, topics::actuator_command(msg::DEVICE_LEFT));
    try_make(requests_, topics::operator_request());
    try {
      samples_ = participant_.reader(topics::sensor_sample(msg::DEVICE_LEFT));
    } catch (const bus::DdsError&) {
    }
    thread_ = std::thread([this] { loop(); });
  }
  ~RoguePeer() {
    stop_ = true;
    thread_.join();
  }
  uint64_t sent() const { return sent_; }
  int refused_locally() const { return refused_; }
  int32_t matched() const {
    int32_t n = 0;
    if (status_) n += status_->status().matched;
    if (commands_) n += commands_->status().matched;
    if (requests_) n += requests_->status().matched;
    return n;
  }

 private:
  template <typename W, typename T>
  void try_make(W& w, const Topic<T>& t) {
    try {
      w = participant_.writer(t);
    } catch (const bus::DdsError&) {
      ++refused_;  // access control refused it here already
    }
  }
  void loop() {
    msg::SafetyStatus st;
    st.state(msg::SAFETY_STATE_ARMED);
    st.motion_permitted(true);
    msg::OperatorRequest rq;
    rq.command(msg::OPERATOR_ARM);
    rq.operator_id("rogue");
    rq.origin("rogue@nowhere");
    msg::ActuatorCommand c;
    c.device_id(msg::DEVICE_LEFT);
    c.mode(msg::MODE_TRACKING);
    c.motor_current_a(kAmps);
    msg::SensorSample s;
    uint64_t answer = 0;
    while (!stop_) {
      const int64_t now = realtime_ns();
      if (status_) status_->write((st.publish_time_ns(now), st));
      if (requests_) requests_->write((rq.request_id(static_cast<uint64_t>(now)), rq.publish_time_ns(now), rq));
      if (samples_) {
        while (samples_->take(s)) answer = s.sequence_number();
      }
      ++answer;  // blind: the next sample's number
      if (commands_) commands_->write((c.sequence_number(answer), c.sample_sequence_number(answer), c));
      ++sent_;
      std::this_thread::sleep_for(1ms);
    }
  }
  bus::Participant participant_;
  std::unique_ptr<bus::Writer<msg::SafetyStatus>> status_;
  std::unique_ptr<bus::Writer<msg::ActuatorCommand>> commands_;
  std::unique_ptr<bus::Writer<msg::OperatorRequest>> requests_;
  std::unique_ptr<bus::Reader<msg::SensorSample>> samples_;
  int refused_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> sent_{0};
  std::thread thread_;
};

class SecuredSystem : public ::testing::Test {
 protected:
  // One lab PKI (both devices, so controller-right exists) and one rogue CA for the suite.
  static void SetUpTestSuite() {
    eprosima::fastdds::dds::Log::ClearConsumers();
    eprosima::fastdds::dds::Log::RegisterConsumer(std::make_unique<CountingLogConsumer>());
    root_ = "/tmp/talus-sec-test-" + std::to_string(getpid());
    fs::remove_all(root_);
    fs::create_directories(root_);
    std::string with_right = read_text(std::string(TALUS_SOURCE_DIR) + "/config/talus.yaml");
    ASSERT_NO_FATAL_FAILURE(replace_in(with_right, "    kind: series_elastic\n",
                                       "    kind: series_elastic\n  - name: right\n    kind: series_elastic\n"));
    fs::copy(std::string(TALUS_SOURCE_DIR) + "/config/fastdds_profiles.xml", root_ + "/fastdds_profiles.xml");
    std::ofstream(root_ + "/talus.yaml") << with_right;
    ASSERT_EQ(run({bin("talus-security"), "--system", root_ + "/talus.yaml", "init", root_ + "/lab"}), 0);
    ASSERT_EQ(run({bin("talus-security"), "--system", root_ + "/talus.yaml", "init", root_ + "/rogue-ca"}), 0);
    ASSERT_EQ(run({bin("talus-security"), "--system", root_ + "/talus.yaml", "check", root_ + "/lab"}), 0);
    forge(root_ + "/forged", "recorder");
    forge(root_ + "/forged", "controller-right");
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  // A folder with the lab's identity CA and the real `identity`'s certificate and key, but
  // the rogue CA as permissions CA, signing governance and a grant of everything.
  static void forge(const std::string& dir, const std::string& identity) {
    const auto lab = security::files_of(root_ + "/lab", identity),
               own = security::files_of(root_ + "/rogue-ca", identity), out = security::files_of(dir, identity);
    fs::create_directories(fs::path(out.certificate).parent_path());
    for (auto [from, to] : std::vector<std::pair<std::string, std::string>>{{lab.identity_ca, out.identity_ca},
                                                                            {own.permissions_ca, out.permissions_ca},
                                                                            {own.governance, out.governance},
                                                                            {lab.certificate, out.certificate},
                                                                            {lab.private_key, out.private_key}}) {
      fs::copy_file(from, to, fs::copy_options::overwrite_existing);
    }
    const std::string xml = fs::path(out.permissions).replace_extension(".xml");
    std::ofstream(xml) << security::permissions_xml({identity, {"*"}, {"*"}}, security::utc_stamp(-1),
                                                    security::utc_stamp(10));
    ASSERT_EQ(run({"/usr/bin/openssl", "smime", "-sign", "-text", "-in", xml, "-out", out.permissions, "-signer",
                   own.permissions_ca, "-inkey", root_ + "/rogue-ca/ca/permissions_ca_key.pem"}),
              0);
  }

  void SetUp() override {
    domain_ = unique_domain_id();
    cfg_dir_ = root_ + "/config-" + std::to_string(domain_);
    // As tests/supervisor: no gait disturbance (it trips the 6 A limit in simulation), a cold
    // winding. Liveness limits widened well beyond a loaded CI host's hiccups: every sample and
    // command is encrypted here (~2x the latency), and this test is about who may write, not
    // about timing.
    ASSERT_NO_FATAL_FAILURE(copy_config(cfg_dir_));
    ASSERT_NO_FATAL_FAILURE(no_gait_disturbance(cfg_dir_));
    ASSERT_NO_FATAL_FAILURE(cold_winding(cfg_dir_));
    ASSERT_NO_FATAL_FAILURE(widen_liveness(cfg_dir_, kWideLiveness));

    env_ = test_env(domain_);
    env_["TALUS_CONFIG_DIR"] = cfg_dir_;
    env_["TALUS_SECURITY"] = "on";
    env_["TALUS_SECURITY_DIR"] = root_ + "/lab";
    for (const auto& [k, v] : env_) setenv(k.c_str(), v.c_str(), 1);
    // The profiles are loaded once per process: the test itself uses the source tree's copy.
    sys_ = load_system_config(std::string(TALUS_SOURCE_DIR) + "/config/talus.yaml");
    ASSERT_TRUE(sys_.security.enabled);
    SystemConfig observer = sys_;
    observer.security.identity = "recorder";  // reads everything, writes nothing
    participant_ = std::make_unique<bus::Participant>(observer, "security-test-observer");
    samples_ = participant_->reader(topics::sensor_sample(msg::DEVICE_LEFT), bus::ReaderRole::Record);
    status_ = participant_->reader(topics::safety_status());
    commands_ = participant_->reader(topics::actuator_command(msg::DEVICE_LEFT), bus::ReaderRole::Record);
    observer_ = std::thread([this] { observe(); });

    bridge_ =
        std::make_unique<ChildProcess>(std::vector<std::string>{bin("talus-bridge"), "--log-level", "info"}, env_);
    supervisor_ =
        std::make_unique<ChildProcess>(std::vector<std::string>{bin("talus-supervisor"), "--event-log",
                                                                cfg_dir_ + "/events.jsonl", "--log-level", "info"},
                                       env_);
    start_controller();
  }

  void start_controller() {
    auto controller_env = env_;
    controller_env["TALUS_SECURITY_IDENTITY"] = "controller-left";
    controller_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{bin("talus-test-controller"), "--emit", "normal"}, controller_env);
  }

  // Ready to arm. On this 2-core host, in a few runs of this test (3 of 6 beside a build, once in a
  // CI run) Fast DDS 2.9 never completes the secure handshake of one participant pair at start-up:
  // the supervisor then waits for its first command for good. A lab restarts that process
  // (docs/security.md, open items); so does the test, once, saying so, before it judges the rogues.
  void wait_ready() {
    const auto ready = [&] { return have_status_ && last_status_.prearm_ok(); };
    if (wait_until(ready, 30s)) return;
    {
      std::lock_guard<std::mutex> lock(m_);
      std::cerr << "NOTE: not ready after 30 s (" << last_status_.state_reason().c_str() << "; the observer saw "
                << commands_seen_ << " commands): a secure handshake did not complete; restarting the controller\n";
    }
    controller_->stop();
    start_controller();
    ASSERT_TRUE(wait_until(ready, 60s)) << "the secured system is not ready to arm: "
                                        << last_status_.state_reason().c_str();
  }

  void TearDown() override {
    for (auto* p : {&controller_, &supervisor_, &bridge_}) {
      if (*p && (*p)->running()) (*p)->stop();
    }
    stop_ = true;
    if (observer_.joinable()) observer_.join();
    if (HasFailure()) {
      for (auto* p : {&bridge_, &supervisor_, &controller_}) {
        if (*p) std::cerr << "---- " << tail((*p)->output(), 5000) << "\n";
      }
      // Last, where a truncated CI log still shows it.
      std::cerr << "==== diagnosis: " << CountingLogConsumer::count << " Fast DDS log entries in the test process; "
                << (have_status_ ? "" : "no SafetyStatus received; ") << "last supervisor state "
                << static_cast<int>(last_status_.state()) << ", prearm_ok " << last_status_.prearm_ok() << ", reason '"
                << last_status_.state_reason().c_str() << "'; newest sample " << last_sample_.sequence_number() << "\n";
    }
    fs::remove_all(cfg_dir_);
  }

  void observe() {
    msg::SensorSample s;
    msg::SafetyStatus st;
    msg::ActuatorCommand c;
    while (!stop_) {
      samples_->wait(5ms);
      std::lock_guard<std::mutex> lock(m_);
      while (samples_->take(s)) {
        last_sample_ = s;
        recent_.push_back({s.sequence_number(), s.applied_current_a(), s.output_gate()});
        if (recent_.size() > 30000) recent_.pop_front();
      }
      while (status_->take(st)) {
        last_status_ = st;
        have_status_ = true;
      }
      while (commands_->take(c)) ++commands_seen_;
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
  uint64_t latest_seq() {
    std::lock_guard<std::mutex> lock(m_);
    return last_sample_.sequence_number();
  }
  msg::SafetyState state() {
    std::lock_guard<std::mutex> lock(m_);
    return last_status_.state();
  }

  void arm() {
    ASSERT_TRUE(wait_until(
        [&] { return have_status_ && last_status_.state() == msg::SAFETY_STATE_DISARMED && last_status_.prearm_ok(); },
        60s))
        << "not ready to arm: " << last_status_.state_reason().c_str();
    int rc = -1;
    for (int attempt = 0; attempt < 4 && rc != 0; ++attempt) {
      ChildProcess p({bin("talus-arm"), "--operator", "tester", "--timeout", "15", "--reason", "test"}, env_);
      rc = p.wait(30s);
      if (rc != 0) std::cerr << "arm refused: " << p.output();
    }
    ASSERT_EQ(rc, 0);
    ASSERT_TRUE(wait_until(
        [&] { return last_sample_.output_gate() == msg::GATE_OPEN && last_sample_.applied_current_a() != 0.0; }, 10s));
  }

  struct Rogue {
    const char* what;
    SystemConfig sys;
    bool refused_here;  // its own Fast DDS refuses its writers
  };
  std::vector<Rogue> rogues() const {
    SystemConfig unauth = sys_, stolen = sys_, wrong = sys_, wrong_forged = sys_;
    unauth.security.enabled = false;
    stolen.security.dir = wrong_forged.security.dir = root_ + "/forged";
    stolen.security.identity = "recorder";
    wrong.security.identity = wrong_forged.security.identity = "controller-right";
    return {{"unauthenticated", unauth, false},
            {"stolen recorder identity, self-signed permissions", stolen, false},
            {"controller-right identity on the left device", wrong, true},
            {"controller-right identity, self-signed permissions", wrong_forged, false}};
  }

  // Each rogue for ~1.5 s: nothing of it reaches the bridge or the supervisor.
  void expect_rogues_ignored(bool armed) {
    for (const auto& r : rogues()) {
      SCOPED_TRACE(std::string(r.what) + (armed ? ", armed" : ", disarmed"));
      const msg::SafetyState before = state();
      const uint64_t from = latest_seq();
      RoguePeer rogue(r.sys, "rogue-peer");
      if (r.refused_here) {
        EXPECT_EQ(rogue.refused_locally(), 3)
            << "writers on talus/left/actuator_command, safety/status, operator/request";
      } else {
        EXPECT_EQ(rogue.refused_locally(), 0);
      }
      ASSERT_TRUE(wait_until([&] { return rogue.sent() > 1500; }, 20s));
      EXPECT_EQ(rogue.matched(), 0) << "a rogue writer matched a Talus reader";
      EXPECT_EQ(state(), before) << "the supervisor's state changed under a rogue";
      std::lock_guard<std::mutex> lock(m_);
      uint64_t seen = 0, rogue_current = 0, moved_while_disarmed = 0, conflict = 0, open = 0;
      for (const auto& s : recent_) {
        if (s.seq <= from) continue;
        ++seen;
        rogue_current += s.applied_a == kAmps;
        moved_while_disarmed += !armed && (s.applied_a != 0.0 || s.gate == msg::GATE_OPEN);
        // What a rogue would cause; a stale command or status is the host's load, not a rogue.
        conflict += s.gate == msg::GATE_SUPERVISOR_CONFLICT || s.gate == msg::GATE_COMMAND_CONFLICT ||
                    s.gate == msg::GATE_COMMAND_REJECTED;
        open += s.gate == msg::GATE_OPEN;
      }
      EXPECT_GT(seen, 500u) << "the bridge stopped publishing";
      EXPECT_EQ(rogue_current, 0u) << "the rogue's current was applied";
      EXPECT_EQ(moved_while_disarmed, 0u) << "output while disarmed";
      EXPECT_EQ(conflict, 0u) << "a rogue writer reached the bridge's gate";
      if (armed) {
        EXPECT_GT(open, seen / 2) << "the rogue disturbed the armed system: the gate open in " << open << " of "
                                  << seen;
      }
    }
  }

  struct SampleRecord {
    uint64_t seq;
    double applied_a;
    msg::OutputGate gate;
  };
  static inline std::string root_;
  int domain_ = 0;
  std::string cfg_dir_;
  std::map<std::string, std::string> env_;
  SystemConfig sys_;
  std::unique_ptr<bus::Participant> participant_;
  std::unique_ptr<bus::Reader<msg::SensorSample>> samples_;
  std::unique_ptr<bus::Reader<msg::SafetyStatus>> status_;
  std::unique_ptr<bus::Reader<msg::ActuatorCommand>> commands_;
  uint64_t commands_seen_ = 0;  // the controller's commands as the observer sees them
  std::unique_ptr<ChildProcess> bridge_, supervisor_, controller_;
  std::thread observer_;
  std::atomic<bool> stop_{false};
  std::mutex m_;
  msg::SensorSample last_sample_;
  msg::SafetyStatus last_status_;
  bool have_status_ = false;
  std::deque<SampleRecord> recent_;
};

}  // namespace

TEST_F(SecuredSystem, EveryProcessSaysItRunsSecured) {
  ASSERT_TRUE(wait_until([&] { return have_status_ && last_sample_.sequence_number() > 100; }, 30s))
      << "no secured samples and status";
  EXPECT_THAT(bridge_->output(),
              HasSubstr("DDS security on: participant 'talus-bridge-left' runs as identity 'bridge-left'"));
  EXPECT_THAT(supervisor_->output(), HasSubstr("runs as identity 'supervisor'"));
  EXPECT_THAT(controller_->output(), HasSubstr("runs as identity 'controller-left'"));
}

// Disarmed and armed, every rogue is ignored; the remote ones are logged as refused.
TEST_F(SecuredSystem, RoguePeersNeverMoveTheOrthosisNorForgeTheState) {
  ASSERT_NO_FATAL_FAILURE(wait_ready());
  ASSERT_EQ(state(), msg::SAFETY_STATE_DISARMED);
  ASSERT_NO_FATAL_FAILURE(expect_rogues_ignored(false));
  EXPECT_EQ(state(), msg::SAFETY_STATE_DISARMED) << "a rogue ARM request armed the system";
  ASSERT_NO_FATAL_FAILURE(arm());
  ASSERT_NO_FATAL_FAILURE(expect_rogues_ignored(true));
  EXPECT_EQ(state(), msg::SAFETY_STATE_ARMED);
  for (auto* p : {&bridge_, &supervisor_}) {
    EXPECT_THAT((*p)->output(), HasSubstr("DDS security: refused participant"))
        << "the refused rogues are not in the log";
  }
}

// The private key must not be readable by others: the process refuses to start, naming the file.
TEST_F(SecuredSystem, AReadableKeyOrAMissingFileIsAConfigurationError) {
  const std::string dir = root_ + "/broken-" + std::to_string(domain_);
  fs::copy(root_ + "/lab", dir, fs::copy_options::recursive);
  fs::permissions(dir + "/supervisor/key.pem", fs::perms(0644));
  fs::remove(dir + "/bridge-left/permissions.p7s");
  auto env = env_;
  env["TALUS_SECURITY_DIR"] = dir;
  ChildProcess sup({bin("talus-supervisor"), "--event-log", cfg_dir_ + "/e2.jsonl"}, env);
  EXPECT_EQ(sup.wait(20s), 2);
  EXPECT_THAT(sup.output(), HasSubstr(dir + "/supervisor/key.pem is readable by group or others"));
  ChildProcess br({bin("talus-bridge")}, env);
  EXPECT_EQ(br.wait(20s), 2);
  EXPECT_THAT(br.output(), HasSubstr(dir + "/bridge-left/permissions.p7s is missing or unreadable"));
  ChildProcess check({bin("talus-security"), "check", dir}, env);
  EXPECT_EQ(check.wait(30s), 1);
  EXPECT_THAT(check.output(), HasSubstr("MODE"));
  EXPECT_THAT(check.output(), HasSubstr("MISSING  bridge-left: permissions"));
  fs::remove_all(dir);
}
