// talus-dashboard against the real processes (talus-supervisor, talus-bridge sim-sea,
// talus-controller) on a DDS domain of its own, driven from outside by node scripts:
//   Browser   headless Chromium (Debian's /usr/bin/chromium via playwright-core) clicks the page
//   Foxglove  @foxglove/ws-protocol subscribes, decodes with the advertised omgidl schemas
//   Abuse     malformed/oversized messages, forged commands, 100 clients, clients that stop reading
// This process watches the bridge's SensorSample and the SafetyStatus over DDS itself, so the
// effect of a click is checked where it matters (applied_current_a at the bridge), not on the page.
// Bounds are generous (a loaded 2-core CI host); latencies are printed, never asserted.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>

#include "child_process.hpp"
#include "talus/bus.hpp"
#include "talus/clock.hpp"
#include "talus/safety/names.hpp"
#include "test_config.hpp"

using namespace talus;
using namespace talus::testing;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

struct SampleRec {
  int64_t rx_ns;  // CLOCK_REALTIME at reception here
  uint64_t seq;
  double applied_a;
  msg::OutputGate gate;
};
struct StatusRec {
  int64_t rx_ns;
  msg::SafetyState state;
};

constexpr const char* kUser = "alice";
constexpr const char* kPassword = "treadmill-2026";

class DashboardSystem : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = unique_domain_id();
    tag_ = std::to_string(getpid()) + "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
    cfg_dir_ = "/tmp/talus-dash-test-" + tag_;
    // As tests/supervisor: a gait without the stance disturbance (which trips the 6 A peak in
    // simulation), a cold winding, liveness limits widened for a loaded CI host, UDP only. The
    // shipped -25 deg ankle limit stays: sim-sea cannot reach it, so nothing trips on its own.
    ASSERT_NO_FATAL_FAILURE(copy_config(cfg_dir_));
    ASSERT_NO_FATAL_FAILURE(no_gait_disturbance(cfg_dir_));
    ASSERT_NO_FATAL_FAILURE(cold_winding(cfg_dir_));
    ASSERT_NO_FATAL_FAILURE(widen_liveness(cfg_dir_, kSupervisorTestLiveness));
    ASSERT_NO_FATAL_FAILURE(udp_only(cfg_dir_));
    ASSERT_NO_FATAL_FAILURE(free_dashboard_port(cfg_dir_));

    env_ = test_env(domain_);
    env_["TALUS_CONFIG_DIR"] = cfg_dir_;
    for (const auto& [k, v] : env_) setenv(k.c_str(), v.c_str(), 1);

    artifacts_ =
        std::string(TALUS_DASHBOARD_ARTIFACTS) + "/" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(artifacts_);
    fs::create_directories(artifacts_);
    trials_ = cfg_dir_ + "/trials";
    fs::create_directories(trials_ + "/sim-rig");

    // The operator, as a lab would add one.
    ChildProcess user({"/bin/bash", "-c",
                       "printf '%s\\n' '" + std::string(kPassword) + "' | " + bin("talus-dashboard-user") + " add " +
                           kUser + " --password-stdin"},
                      env_);
    ASSERT_EQ(user.wait(60s), 0) << user.output();

    sys_ = load_system_config(std::string(TALUS_SOURCE_DIR) + "/config/talus.yaml");
    participant_ = std::make_unique<bus::Participant>(sys_, "dashboard-test");
    samples_ = participant_->reader(topics::sensor_sample(msg::DEVICE_LEFT), bus::ReaderRole::Record);
    status_ = participant_->reader(topics::safety_status());
    observer_ = std::thread([this] { observe(); });
  }

  void TearDown() override {
    for (auto* p : {&dashboard_, &controller_, &bridge_, &supervisor_}) {
      if (*p && (*p)->running()) (*p)->stop();
    }
    stop_ = true;
    observer_.join();
    if (HasFailure()) {
      for (auto* p : {&supervisor_, &bridge_, &controller_, &dashboard_}) {
        if (*p) std::cerr << "---- " << (*p)->log_path() << "\n" << (*p)->output().substr(0, 5000) << "\n";
      }
    }
    fs::remove_all(cfg_dir_);
  }

  void observe() {
    msg::SensorSample s;
    msg::SafetyStatus st;
    while (!stop_) {
      samples_->wait(5ms);
      std::lock_guard<std::mutex> lock(m_);
      while (samples_->take(s)) {
        samples_log_.push_back({realtime_ns(), s.sequence_number(), s.applied_current_a(), s.output_gate()});
        if (samples_log_.size() > 400000) samples_log_.pop_front();
      }
      while (status_->take(st)) {
        if (status_log_.empty() || status_log_.back().state != st.state())
          status_log_.push_back({realtime_ns(), st.state()});
        last_state_ = st.state();
        prearm_ok_ = st.prearm_ok();
      }
    }
  }

  bool wait_until(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      {
        std::lock_guard<std::mutex> lock(m_);
        if (pred()) return true;
      }
      std::this_thread::sleep_for(20ms);
    }
    std::lock_guard<std::mutex> lock(m_);
    return pred();
  }

  void start_system(bool controller = true) {
    supervisor_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{bin("talus-supervisor"), "--event-log", cfg_dir_ + "/events.jsonl"}, env_,
        artifacts_ + "/supervisor.log");
    bridge_ = std::make_unique<ChildProcess>(std::vector<std::string>{bin("talus-bridge"), "--device", "left"}, env_,
                                             artifacts_ + "/bridge.log");
    if (controller) {
      controller_ = std::make_unique<ChildProcess>(
          std::vector<std::string>{bin("talus-controller"), "--device", "left"}, env_, artifacts_ + "/controller.log");
    }
    const std::string url_file = cfg_dir_ + "/dashboard.url";
    dashboard_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{bin("talus-dashboard"), "--url-file", url_file, "--trials-dir", trials_}, env_,
        artifacts_ + "/dashboard.log");
    ASSERT_TRUE(wait_until([&] { return fs::exists(url_file) || !dashboard_->running(); }, 60s));
    ASSERT_TRUE(dashboard_->running()) << dashboard_->output();
    url_ = read_text(url_file);
    url_.erase(url_.find_last_not_of("\n ") + 1);
    std::cerr << "dashboard at " << url_ << " (DDS domain " << domain_ << ")\n";
    ASSERT_TRUE(
        wait_until([&] { return last_state_ == msg::SAFETY_STATE_DISARMED && (!controller || prearm_ok_); }, 60s))
        << "the system did not become ready to arm";
  }

  // Runs a node script of tests/dashboard/js (copied next to its node_modules at build time).
  int node(const std::string& script, std::map<std::string, std::string> extra, std::string& out,
           std::chrono::seconds timeout = 300s) {
    auto env = env_;
    env["DASH_URL"] = url_;
    env["ARTIFACTS"] = artifacts_;
    env["DASH_USER"] = kUser;
    env["DASH_PASSWORD"] = kPassword;
    env["DASH_PID"] = std::to_string(dashboard_->pid());
    for (auto& [k, v] : extra) env[k] = v;
    ChildProcess p({"/usr/bin/env", "node", std::string(TALUS_DASHBOARD_JS) + "/" + script}, env,
                   artifacts_ + "/" + script + ".log");
    const int rc = p.wait(std::chrono::duration_cast<std::chrono::milliseconds>(timeout));
    if (rc < 0) p.stop();
    out = p.output();
    std::cerr << "---- node " << script << " (exit " << rc << ")\n" << out << "\n";
    return rc;
  }

  static std::map<std::string, std::string> results(const std::string& out) {
    std::map<std::string, std::string> r;
    std::regex re(R"(^RESULT (\w+)=(.*)$)");
    std::stringstream ss(out);
    std::string line;
    while (std::getline(ss, line)) {
      std::smatch m;
      if (std::regex_match(line, m, re)) r[m[1]] = m[2];
    }
    return r;
  }

  int domain_ = 0;
  std::string tag_, cfg_dir_, artifacts_, trials_, url_;
  std::map<std::string, std::string> env_;
  SystemConfig sys_;
  std::unique_ptr<bus::Participant> participant_;
  std::unique_ptr<bus::Reader<msg::SensorSample>> samples_;
  std::unique_ptr<bus::Reader<msg::SafetyStatus>> status_;
  std::thread observer_;
  std::atomic<bool> stop_{false};
  std::mutex m_;
  std::deque<SampleRec> samples_log_;
  std::vector<StatusRec> status_log_;
  msg::SafetyState last_state_ = msg::SAFETY_STATE_BOOT;
  bool prearm_ok_ = false;
  std::unique_ptr<ChildProcess> supervisor_, bridge_, controller_, dashboard_;
};

// The operator's session in a real browser: live data, banner, e-stop to zero output, arm
// refused without login, login/reset/re-arm, a killed controller, review and PNG export.
TEST_F(DashboardSystem, BrowserOperatorSession) {
  // A recorded trial for review mode: the rig offline (talus-sim --rig), 4 s at 1 kHz.
  ChildProcess sim({bin("talus-sim"), "--rig", "--ticks", "4000", "--mcap", trials_ + "/sim-rig/rig.mcap", "--quiet"},
                   env_);
  ASSERT_EQ(sim.wait(120s), 0) << sim.output();
  ASSERT_NO_FATAL_FAILURE(start_system());
  std::string out;
  const int rc = node("browser.mjs", {{"CONTROLLER_PID", std::to_string(controller_->pid())}}, out, 420s);
  ASSERT_EQ(rc, 0) << "browser scenario failed (screenshots in " << artifacts_ << ")";
  const auto r = results(out);
  ASSERT_TRUE(r.count("estop_click_ms")) << out;
  const int64_t click_ns = static_cast<int64_t>(std::stod(r.at("estop_click_ms")) * 1e6);

  std::lock_guard<std::mutex> lock(m_);
  // ARMED when the page's click handler ran (the page re-arms and tries again otherwise).
  msg::SafetyState at_click = msg::SAFETY_STATE_BOOT;
  for (const auto& s : status_log_) {
    if (s.rx_ns <= click_ns) at_click = s.state;
  }
  EXPECT_EQ(at_click, msg::SAFETY_STATE_ARMED)
      << "the supervisor was " << safety::state_name(at_click) << " at the click";
  // Before the click the bridge was driving the motor (armed from the page), after it zero.
  bool open_before = false;
  const SampleRec* zero = nullptr;
  for (const auto& s : samples_log_) {
    if (s.rx_ns < click_ns && s.rx_ns > click_ns - 2'000'000'000 && s.gate == msg::GATE_OPEN && s.applied_a != 0)
      open_before = true;
    if (s.rx_ns >= click_ns && s.applied_a == 0.0 && s.gate != msg::GATE_OPEN) {
      zero = &s;
      break;
    }
  }
  EXPECT_TRUE(open_before) << "the bridge was not applying current in the 2 s before the e-stop click";
  ASSERT_NE(zero, nullptr) << "no zero-output sample after the e-stop click";
  const StatusRec* estopped = nullptr;
  for (const auto& s : status_log_) {
    if (s.rx_ns >= click_ns - 50'000'000 && s.state == msg::SAFETY_STATE_ESTOPPED) {
      estopped = &s;
      break;
    }
  }
  ASSERT_NE(estopped, nullptr) << "the supervisor never reported ESTOPPED after the click";
  std::printf("MEASURED e-stop click -> supervisor ESTOPPED seen here: %.1f ms\n", (estopped->rx_ns - click_ns) * 1e-6);
  std::printf("MEASURED e-stop click -> bridge applied_current_a == 0 (gate %d, sample %llu): %.1f ms\n",
              static_cast<int>(zero->gate), static_cast<unsigned long long>(zero->seq),
              (zero->rx_ns - click_ns) * 1e-6);
  // Nothing ever applied current again until the page's reset and re-arm.
  EXPECT_TRUE(r.count("rearmed")) << out;
}

// Foxglove's own client library: the advertised omgidl schemas decode the live CDR samples.
TEST_F(DashboardSystem, FoxgloveClientDecodesLiveTopics) {
  ASSERT_NO_FATAL_FAILURE(start_system());
  std::string out;
  ASSERT_EQ(node("foxglove.mjs", {}, out, 180s), 0);
  const auto r = results(out);
  EXPECT_GT(std::stoi(r.count("sensor_samples") ? r.at("sensor_samples") : "0"), 100);
  EXPECT_GT(std::stoi(r.count("status_samples") ? r.at("status_samples") : "0"), 5);
}

// Bad input and load: nothing arms, the dashboard stays responsive and bounded, e-stop works.
TEST_F(DashboardSystem, BadInputAndLoadNeverArmAndStayResponsive) {
  ASSERT_NO_FATAL_FAILURE(start_system());
  std::string out;
  ASSERT_EQ(node("abuse.mjs", {}, out, 300s), 0);
  const auto r = results(out);
  EXPECT_EQ(r.count("estop_ok") ? r.at("estop_ok") : "", "true");
  std::lock_guard<std::mutex> lock(m_);
  for (const auto& s : status_log_) {
    EXPECT_NE(s.state, msg::SAFETY_STATE_ARMED) << "something armed the system during the abuse test";
  }
  EXPECT_EQ(status_log_.back().state, msg::SAFETY_STATE_ESTOPPED);
  EXPECT_TRUE(dashboard_->running());
}

// TLS for lab networks: certificate and key files named in dashboard.yaml (relative to the
// config folder), a self-signed pair made here with openssl.
TEST_F(DashboardSystem, TlsFromConfigServesThePageAndTheEstop) {
  fs::create_directories(cfg_dir_ + "/tls");
  ChildProcess gen(
      {"/usr/bin/openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", cfg_dir_ + "/tls/key.pem",
       "-out", cfg_dir_ + "/tls/cert.pem", "-days", "2", "-subj", "/CN=127.0.0.1"},
      {}, cfg_dir_ + "/openssl.log");
  ASSERT_EQ(gen.wait(60s), 0) << gen.output();
  std::string dash = read_text(cfg_dir_ + "/dashboard.yaml");
  replace_in(dash, "    enabled: false", "    enabled: true");
  replace_in(dash, "    certificate: \"\" ", "    certificate: tls/cert.pem ");
  replace_in(dash, "    private_key: \"\" ", "    private_key: tls/key.pem ");
  std::ofstream(cfg_dir_ + "/dashboard.yaml") << dash;
  ASSERT_NO_FATAL_FAILURE(start_system(false));
  std::string out;
  ASSERT_EQ(node("tls.mjs", {}, out, 120s), 0);
  EXPECT_TRUE(wait_until([&] { return last_state_ == msg::SAFETY_STATE_ESTOPPED; }, 10s));
}

}  // namespace
