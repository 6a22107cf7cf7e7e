// talus-bench-reaction: how long from the SensorSample that violates a limit to zero motor
// output at the bridge, measured on real processes over DDS (issue 5: at most 2 bridge ticks on
// one host). Prints numbers; asserts nothing.
//
// It starts talus-bridge (sim-sea) and talus-supervisor with a private copy of config/, and plays
// the controller (answers every sample, sends controller heartbeats) and the operator (ARM,
// RESET over DDS) itself. Each trial: arm, drive 0.5 A, step to 3 A. The measured motor current
// crosses the peak limit (lowered to 2 A for the bench, the only change to config/safety.yaml)
// at a known sample k; the first sample j > k whose applied current is 0 with the gate closed
// marks zero output over the interval ending at j. Reported per trial:
//   ticks    = j - k                      (bridge ticks from the violating sample)
//   e2e      = publish(j) - publish(k)    (bridge clock)
//   detect   = the trip's time_ns (stamped by the supervisor when it judged the sample) - publish(k)
//   seen     = when this (non-real-time) program received a status covering k - publish(k)
//   gate     = the bridge's output_gate at j (GATE_NOT_ARMED: zeroed by the supervisor's verdict)
//   missed   = the supervisor tripped on a later sample than k (it skipped k)
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "talus/bus.hpp"
#include "talus/clock.hpp"
#include "talus/heartbeat.hpp"
#include "talus/process.hpp"

extern char** environ;

using namespace talus;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

constexpr double kPeakLimitA = 2.0;
constexpr double kStepA = 3.0;
constexpr double kNormalA = 0.5;

class Child {
 public:
  Child(const std::vector<std::string>& argv, const std::string& log) {
    std::vector<char*> args;
    args.reserve(argv.size() + 1);
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    if (posix_spawn(&pid_, args[0], &fa, nullptr, args.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
    if (pid_ < 0) throw std::runtime_error("cannot start " + argv[0]);
  }
  ~Child() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    for (int i = 0; i < 300; ++i) {
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) return;
      std::this_thread::sleep_for(10ms);
    }
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }

 private:
  pid_t pid_ = -1;
};

std::string read_file(const std::string& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void replace_in(std::string& text, const std::string& a, const std::string& b, const std::string& file) {
  const auto pos = text.find(a);
  if (pos == std::string::npos) throw std::runtime_error(file + ": expected '" + a + "' in the shipped config");
  text.replace(pos, a.size(), b);
}

struct Stats {
  std::vector<double> v;
  void add(double x) { v.push_back(x); }
  double pct(double p) {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    const std::size_t i =
        std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(p / 100.0 * v.size())) - (p > 0 ? 1 : 0));
    return v[i];
  }
};

class Bench {
 public:
  Bench(const SystemConfig& sys, bool lockstep)
      : sys_(sys),
        lockstep_(lockstep),
        participant_(sys, "talus-bench-reaction"),
        samples_(participant_.reader(topics::sensor_sample(msg::DEVICE_LEFT), bus::ReaderRole::Record)),
        status_(participant_.reader(topics::safety_status())),
        commands_(participant_.writer(topics::actuator_command(msg::DEVICE_LEFT))),
        heartbeat_(participant_, msg::ROLE_CONTROLLER, "left"),
        requests_(participant_.writer(topics::operator_request())),
        responses_(participant_.reader(topics::operator_response())) {}

  // Answers samples, tracks the newest status; `on_sample` sees every sample.
  template <typename F>
  void pump(std::chrono::nanoseconds d, F&& on_sample) {
    const int64_t end = monotonic_ns() + d.count();
    msg::SensorSample s;
    msg::SafetyStatus st;
    while (monotonic_ns() < end) {
      samples_->wait(2ms);
      while (status_->take(st)) on_status(st);
      while (samples_->take(s)) {
        answer(s);
        last_current_ = std::fabs(s.motor_current_a());
        on_sample(s);
      }
      while (status_->take(st)) on_status(st);
      heartbeat();
    }
  }

  void on_status(const msg::SafetyStatus& st) {
    state_ = st.state();
    prearm_ok_ = st.prearm_ok();
    reason_ = st.state_reason().c_str();
    if (watch_ && !verdict_ns_ && st.evaluated_sample_sequence_number()[0] >= watch_k_ &&
        st.state() != msg::SAFETY_STATE_ARMED) {
      verdict_rx_ns_ = realtime_ns();
      verdict_ns_ = st.latched_trips().empty() ? verdict_rx_ns_ : st.latched_trips()[0].time_ns();
      trip_seq_ = st.latched_trips().empty() ? 0 : st.latched_trips()[0].sample_sequence_number();
    }
  }

  void answer(const msg::SensorSample& s) {
    if (answer_delay_ms > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(answer_delay_ms));
    msg::ActuatorCommand c;
    c.device_id(msg::DEVICE_LEFT);
    c.sequence_number(++cmd_seq_);
    c.sample_sequence_number(s.sequence_number());
    c.sample_hw_time_ns(s.hw_time_ns());
    c.publish_time_ns(realtime_ns());
    c.mode(msg::MODE_TRACKING);
    c.law(msg::LAW_PID);
    c.motor_current_a(current_);
    commands_->write(c);
  }

  void heartbeat() { heartbeat_.tick(true, "talus-bench-reaction", 0, nullptr, nullptr); }

  bool request(msg::OperatorCommand cmd) {
    msg::OperatorRequest r;
    r.request_id(static_cast<uint64_t>(realtime_ns()));
    r.publish_time_ns(realtime_ns());
    r.command(cmd);
    r.operator_id("bench");
    r.origin("talus-bench-reaction:" + std::to_string(getpid()));
    r.reason("reaction benchmark");
    requests_->write(r);
    msg::OperatorResponse resp;
    bool accepted = false, answered = false;
    const int64_t end = monotonic_ns() + 3'000'000'000;
    while (!answered && monotonic_ns() < end) {
      pump(5ms, [](const msg::SensorSample&) {});
      while (responses_->take(resp)) {
        if (resp.request_id() == r.request_id() && resp.origin() == r.origin()) {
          answered = true;
          accepted = resp.accepted();
        }
      }
    }
    return accepted;
  }

  bool wait_for(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
    const int64_t end = monotonic_ns() + std::chrono::nanoseconds(timeout).count();
    while (monotonic_ns() < end) {
      if (pred()) return true;
      pump(5ms, [](const msg::SensorSample&) {});
    }
    return pred();
  }

  bool discover() {
    return wait_for(
        [&] {
          return requests_->status().matched > 0 && responses_->status().matched > 0 &&
                 commands_->status().matched > 0 && state_ == msg::SAFETY_STATE_DISARMED;
        },
        20s);
  }

  // One trial; false if it could not be run (printed why).
  bool trial(Stats& ticks, Stats& e2e_ms, Stats& verdict_ms, Stats& verdict_rx_ms, int& missed, int& by_verdict) {
    current_ = kNormalA;
    if (state_ == msg::SAFETY_STATE_ARMED) request(msg::OPERATOR_DISARM);  // after an incomplete trial
    if (state_ == msg::SAFETY_STATE_TRIPPED || state_ == msg::SAFETY_STATE_ESTOPPED) {
      if (!wait_for([&] { return false; }, 100ms) && !request(msg::OPERATOR_RESET)) {
        std::fprintf(stderr, "reset refused\n");
        return false;
      }
    }
    if (!wait_for([&] { return state_ == msg::SAFETY_STATE_DISARMED && prearm_ok_; }, 5s)) {
      std::fprintf(stderr, "not ready to arm: %s\n", reason_.c_str());
      return false;
    }
    if (!request(msg::OPERATOR_ARM)) {
      std::fprintf(stderr, "arm refused\n");
      return false;
    }
    bool open = false;
    pump(150ms, [&](const msg::SensorSample& s) { open = s.output_gate() == msg::GATE_OPEN; });
    if (!open || state_ != msg::SAFETY_STATE_ARMED) {
      std::fprintf(stderr, "armed but output not open (state %d)\n", static_cast<int>(state_));
      return false;
    }
    // Step, then watch for the violating sample and the first zero-output sample after it.
    uint64_t k = 0, j = 0;
    int64_t k_pub = 0, j_pub = 0;
    msg::OutputGate j_gate = msg::GATE_OPEN;
    watch_ = false;
    verdict_ns_ = 0;
    current_ = kStepA;
    const int64_t end = monotonic_ns() + 2'000'000'000;
    while (monotonic_ns() < end && !(j && verdict_ns_)) {
      pump(2ms, [&](const msg::SensorSample& s) {
        if (!k && std::fabs(s.motor_current_a()) > kPeakLimitA) {
          k = s.sequence_number();
          k_pub = s.publish_time_ns();
          watch_k_ = k;
          watch_ = true;
        }
        if (k && !j && s.sequence_number() > k && s.applied_current_a() == 0.0 && s.output_gate() != msg::GATE_OPEN) {
          j = s.sequence_number();
          j_pub = s.publish_time_ns();
          j_gate = s.output_gate();
        }
      });
    }
    current_ = 0.0;
    watch_ = false;
    if (!k || !j || !verdict_ns_) {
      std::fprintf(stderr, "trial incomplete (k %llu, j %llu)\n", static_cast<unsigned long long>(k),
                   static_cast<unsigned long long>(j));
      return false;
    }
    ticks.add(static_cast<double>(j - k));
    e2e_ms.add((j_pub - k_pub) * 1e-6);
    verdict_ms.add((verdict_ns_ - k_pub) * 1e-6);
    verdict_rx_ms.add((verdict_rx_ns_ - k_pub) * 1e-6);
    if (trip_seq_ != k) ++missed;
    if (j_gate == msg::GATE_NOT_ARMED) ++by_verdict;
    // The current decays to zero (in lockstep, time moves only as the bridge ticks).
    wait_for([&] { return state_ != msg::SAFETY_STATE_ARMED && last_current_ < 0.1; }, 5s);
    return true;
  }

 private:
  const SystemConfig& sys_;
  bool lockstep_;
  bus::Participant participant_;
  std::unique_ptr<bus::Reader<msg::SensorSample>> samples_;
  std::unique_ptr<bus::Reader<msg::SafetyStatus>> status_;
  std::unique_ptr<bus::Writer<msg::ActuatorCommand>> commands_;
  HeartbeatPublisher heartbeat_;
  std::unique_ptr<bus::Writer<msg::OperatorRequest>> requests_;
  std::unique_ptr<bus::Reader<msg::OperatorResponse>> responses_;
  double current_ = 0.0;

 public:
  double answer_delay_ms = 0.0;

 private:
  uint64_t cmd_seq_ = 0;
  msg::SafetyState state_ = msg::SAFETY_STATE_BOOT;
  bool prearm_ok_ = false;
  std::string reason_;
  double last_current_ = 0.0;
  bool watch_ = false;
  uint64_t watch_k_ = 0, trip_seq_ = 0;
  int64_t verdict_ns_ = 0, verdict_rx_ns_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "talus-bench-reaction: violating sample -> zero motor output at the bridge, on real processes (prints numbers)"};
  CommonOptions common;
  add_common_options(app, common);
  int trials = 100;
  bool lockstep = false;
  bool sched_fifo = false;
  double answer_delay_ms = 0.0;
  app.add_option("--trials", trials, "number of trials (default 100)")->check(CLI::Range(1, 100000));
  app.add_flag("--lockstep", lockstep, "run the bridge in lockstep (expect exactly 1 tick)");
  app.add_flag("--sched-fifo", sched_fifo, "run bridge and supervisor under SCHED_FIFO (needs CAP_SYS_NICE)");
  app.add_option("--answer-delay-ms", answer_delay_ms, "answer each sample this late (a slower law)");
  return run_cli("talus-bench-reaction", app, argc, argv, [&]() -> int {
    // A private copy of config/: the bench's peak-current limit, no gait disturbance.
    const std::string src = common.config_dir.empty() ? default_config_dir() : common.config_dir;
    const std::string dir = "/tmp/talus-bench-reaction-" + std::to_string(getpid());
    fs::remove_all(dir);
    fs::copy(src, dir, fs::copy_options::recursive);
    std::string bridge = read_file(dir + "/bridge.yaml");
    replace_in(bridge, "  disturbance: true", "  disturbance: false", "bridge.yaml");
    if (sched_fifo) replace_in(bridge, "sched_fifo: auto", "sched_fifo: true", "bridge.yaml");
    std::ofstream(dir + "/bridge.yaml") << bridge;
    std::string safety = read_file(dir + "/safety.yaml");
    replace_in(safety, "motor_current_peak_a: 6.0", "motor_current_peak_a: " + std::to_string(kPeakLimitA),
               "safety.yaml");
    replace_in(safety, "    initial_fraction: 1.0", "    initial_fraction: 0.0", "safety.yaml");
    if (sched_fifo) replace_in(safety, "  sched_fifo: auto", "  sched_fifo: true", "safety.yaml");
    std::ofstream(dir + "/safety.yaml") << safety;
    setenv("TALUS_CONFIG_DIR", dir.c_str(), 1);
    common.config_dir = dir;
    if (common.log_level.empty()) common.log_level = "warn";
    const SystemConfig sys = load_system(common, "talus-bench-reaction");
    setenv("TALUS_DOMAIN_ID", std::to_string(sys.domain_id).c_str(), 1);

    const std::string bin = fs::path(argv[0]).parent_path().string();
    std::vector<std::string> bridge_argv{bin + "/talus-bridge"};
    if (lockstep) bridge_argv.push_back("--lockstep");
    Child bridge_proc(bridge_argv, dir + "/bridge.log");
    Child supervisor_proc({bin + "/talus-supervisor", "--event-log", dir + "/events.jsonl"}, dir + "/supervisor.log");
    Bench bench(sys, lockstep);
    bench.answer_delay_ms = answer_delay_ms;
    if (!bench.discover()) {
      std::fprintf(stderr, "bridge/supervisor not found; logs in %s\n", dir.c_str());
      for (const char* log : {"/bridge.log", "/supervisor.log"}) {  // why (a refused config, a crash)
        const std::string text = read_file(dir + log);
        std::fprintf(stderr, "--- %s (end)\n%s\n", log + 1,
                     text.substr(text.size() > 1500 ? text.size() - 1500 : 0).c_str());
      }
      return 1;
    }
    Stats ticks, e2e, verdict, verdict_rx;
    int missed = 0, failed = 0, by_verdict = 0;
    for (int i = 0; i < trials && !shutdown_requested(); ++i) {
      if (!bench.trial(ticks, e2e, verdict, verdict_rx, missed, by_verdict)) ++failed;
    }
    const std::size_t n = ticks.v.size();
    std::printf("talus-bench-reaction: %zu trials (%d incomplete), bridge %s at 1 kHz, domain %d\n", n, failed,
                lockstep ? "lockstep" : "realtime", sys.domain_id);
    std::printf("  violating sample -> zero output   ticks: p50 %.0f  p99 %.0f  max %.0f\n", ticks.pct(50),
                ticks.pct(99), ticks.pct(100));
    std::printf("                                     ms:    p50 %.3f  p99 %.3f  max %.3f\n", e2e.pct(50), e2e.pct(99),
                e2e.pct(100));
    std::printf("  sample published -> trip detected (supervisor)  ms: p50 %.3f  p99 %.3f  max %.3f\n", verdict.pct(50),
                verdict.pct(99), verdict.pct(100));
    std::printf("  sample published -> verdict seen by the bench   ms: p50 %.3f  p99 %.3f  max %.3f\n",
                verdict_rx.pct(50), verdict_rx.pct(99), verdict_rx.pct(100));
    std::printf("  zero output by the supervisor's verdict (GATE_NOT_ARMED at j): %d of %zu\n", by_verdict,
                ticks.v.size());
    std::printf("  trials where the supervisor tripped on a later sample than the first violating one: %d\n", missed);
    std::size_t within2 = 0;
    for (double t : ticks.v) within2 += t <= 2.0;
    std::printf("  trials within 2 ticks: %zu of %zu\n", within2, n);
    fs::remove_all(dir);
    return 0;
  });
}
