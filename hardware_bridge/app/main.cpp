// talus-bridge: the FPGA/IO bridge of one orthosis. Each tick: read the backend, publish the
// SensorSample, wait briefly for the controller's answer, pass it through the OutputGate
// (the bridge's own safety layer) and write the result to the actuator.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <iostream>

#include "bridge_config.hpp"
#include "bridge_tick.hpp"
#include "talus/bus.hpp"
#include "talus/clock.hpp"
#include "talus/heap_count.hpp"
#include "talus/heartbeat.hpp"
#include "talus/limits.hpp"
#include "talus/log_throttle.hpp"
#include "talus/process.hpp"
#include "talus/run_stats.hpp"

using namespace talus;
using namespace talus::bridge;

namespace {

const char* gate_name(msg::OutputGate g) {
  switch (g) {
    case msg::GATE_OPEN:
      return "open";
    case msg::GATE_NO_COMMAND:
      return "no command";
    case msg::GATE_COMMAND_STALE:
      return "command stale";
    case msg::GATE_NOT_ARMED:
      return "not armed";
    case msg::GATE_SUPERVISOR_STALE:
      return "supervisor stale";
    case msg::GATE_HARDWARE_ESTOP:
      return "hardware e-stop";
    case msg::GATE_COMMAND_REJECTED:
      return "command rejected";
    case msg::GATE_CONTROLLER_ZERO:
      return "controller zero";
    case msg::GATE_SUPERVISOR_CONFLICT:
      return "two SafetyStatus writers (a second supervisor, or a forged one)";
    case msg::GATE_COMMAND_CONFLICT:
      return "two command writers (a second controller, or a forged one)";
  }
  return "?";
}

// One bridge per device on the whole network: before this bridge creates a single writer
// (a second sample writer would trip the running rig's supervisor with DUPLICATE_PUBLISHER),
// it listens for another bridge's heartbeat for its device. One seen: refuse, naming the host.
bool refuse_if_device_taken(bus::Participant& p, const BridgeConfig& cfg) {
  if (cfg.duplicate_check_ns <= 0) return true;
  auto heartbeats = p.reader(topics::heartbeat());
  const int64_t end = monotonic_ns() + cfg.duplicate_check_ns;
  msg::Heartbeat hb;
  while (monotonic_ns() < end && !shutdown_requested()) {
    while (heartbeats->take(hb)) {
      if (hb.role() == msg::ROLE_BRIDGE && cfg.device.name == hb.instance().c_str()) {
        throw std::runtime_error(
            "device " + cfg.device.name + " already has a bridge: on host " + hb.host().c_str() + " (pid " +
            std::to_string(hb.pid()) + ", " + hb.status_text().c_str() +
            "); not starting a second one. Stop that one first, or give this bridge another device");
      }
    }
    heartbeats->wait(std::chrono::milliseconds(50));
  }
  return true;
}

class Bridge {
 public:
  Bridge(const BridgeConfig& cfg, const SystemConfig& sys)
      : cfg_(cfg),
        backend_(make_backend(cfg)),
        gate_(cfg.device.id, cfg.gate),
        participant_(sys, "talus-bridge-" + cfg.device.name),
        no_other_bridge_(refuse_if_device_taken(participant_, cfg)),
        sample_writer_(participant_.writer(topics::sensor_sample(cfg.device.id))),
        heartbeat_(participant_, msg::ROLE_BRIDGE, cfg.device.name),
        command_reader_(participant_.reader(topics::actuator_command(cfg.device.id))),
        status_reader_(participant_.reader(topics::safety_status())) {
    sample_.device_id(cfg.device.id);
    if (cfg.gate.assume_armed_for_tests) {
      spdlog::warn("safety.assume_armed_for_tests is ON: the bridge does not wait for the supervisor. TEST ONLY.");
    }
  }

  // One tick; false when the backend ended.
  bool tick() {
    const uint64_t allocs_before = thread_heap_allocations();
    if (!backend_->read(sample_)) {
      spdlog::error("backend {} stopped: {}", backend_->name(), backend_->error());
      return false;
    }
    ++seq_;
    stamp_sample(sample_, cfg_.device.id, seq_, last_, gate_, *backend_, overruns_);
    sample_.publish_time_ns(realtime_ns());
    const int64_t published = monotonic_ns();
    sample_writer_->write(sample_);

    // Wait for the answer to this sample (lockstep: until it comes or the timeout). In lockstep
    // the supervisor's verdict on this very sample is awaited too, so a limit violated at
    // sample k zeroes the output applied after k, deterministically.
    const int64_t wait_until = published + (cfg_.lockstep ? cfg_.lockstep_timeout_ns : cfg_.command_wait_ns);
    const bool need_verdict = cfg_.lockstep && cfg_.lockstep_wait_supervisor && !cfg_.gate.assume_armed_for_tests;
    bool answered = drain();
    auto complete = [&] { return answered && (!need_verdict || verdict_seq_ >= seq_); };
    int64_t resend_at = published + cfg_.lockstep_resend_ns;
    while (!complete() && !shutdown_requested()) {
      const int64_t now = monotonic_ns();
      const int64_t left = wait_until - now;
      if (left <= 0) break;
      if (cfg_.lockstep && now >= resend_at) {
        // The sample or its answer was lost (best effort; or a peer only half discovered):
        // the same sample again, which the controller answers without stepping its law twice.
        sample_.publish_time_ns(realtime_ns());
        sample_writer_->write(sample_);
        ++lockstep_resends_;
        resend_at = now + cfg_.lockstep_resend_ns;
      }
      // Block on whichever answer is still missing: the verdict can lag the command.
      auto& reader =
          answered ? static_cast<bus::ReaderBase&>(*status_reader_) : static_cast<bus::ReaderBase&>(*command_reader_);
      const int64_t slice = cfg_.lockstep ? std::max<int64_t>(0, resend_at - now) : left;
      reader.wait(std::chrono::nanoseconds(std::min<int64_t>({left, slice, 50'000'000})));
      answered = drain() || answered;
    }
    if (answered) latency_.record(answer_time_ - published);
    else gate_.counters().answers_late(gate_.counters().answers_late() + 1);
    if (cfg_.lockstep && !complete()) ++lockstep_timeouts_;
    const GateDecision d = gate_.decide(monotonic_ns(), seq_, sample_.hw_estop_active());
    backend_->write(ActuatorFrame{d.current_a, d.gate == msg::GATE_OPEN});
    if (d.gate != last_.gate && gate_log_.allow(monotonic_ns())) {
      if (const uint64_t more = gate_log_.take_suppressed()) {
        spdlog::info("output gate: {} -> {} ({} more changes not logged)", gate_name(last_.gate), gate_name(d.gate),
                     more);
      } else {
        spdlog::info("output gate: {} -> {}", gate_name(last_.gate), gate_name(d.gate));
      }
    }
    last_ = d;
    tick_allocations_ += thread_heap_allocations() - allocs_before;  // the heartbeat (10 Hz) is not the tick
    maybe_heartbeat();
    return true;
  }

  void run_realtime() {
    PeriodicLoop loop(cfg_.period_ns, cfg_.max_catch_up_ticks);
    loop_ = &loop;
    loop.run(
        [this, &loop] {
          if (stats_from_ns_ > 0 && monotonic_ns() >= stats_from_ns_) restart_stats(loop);
          overruns_ = loop.stats().overruns;
          return tick() && !duration_over();
        },
        [] { return !shutdown_requested(); });
    final_loop_ = loop.stats();
    loop_ = nullptr;
  }

  // Lockstep starts once the controller (and, when its verdicts are awaited, the supervisor)
  // is matched: a sample published before discovery would go unanswered and the run would
  // begin with a timed-out, zero-output tick instead of the first command.
  void run_lockstep() {
    const bool need_supervisor = cfg_.lockstep_wait_supervisor && !cfg_.gate.assume_armed_for_tests;
    spdlog::info("lockstep: waiting for the controller{} before the first tick",
                 need_supervisor ? " and the supervisor" : "");
    auto peers = [&] {
      return sample_writer_->status().matched > 0 && command_reader_->status().matched > 0 &&
             (!need_supervisor || status_reader_->status().matched > 0);
    };
    while (!shutdown_requested() && !peers()) ::usleep(10'000);
    set_limits(duration_s_, max_ticks_);  // --duration counts from the first tick
    while (!shutdown_requested() && tick() && !duration_over()) {
    }
    if (lockstep_resends_ > 0) spdlog::info("lockstep: {} samples published again while unanswered", lockstep_resends_);
    if (lockstep_timeouts_ > 0) {
      spdlog::warn("lockstep: {} ticks advanced after the {} ms timeout without their answer", lockstep_timeouts_,
                   cfg_.lockstep_timeout_ns / 1'000'000);
    }
  }

  // The device sets the tick (udp): read() blocks until its next frame.
  bool device_paced() const { return backend_->pacing() == Pacing::Device; }
  void run_device_paced() {
    while (!shutdown_requested() && tick() && !duration_over()) {
    }
  }

  void stop() {
    backend_->safe_stop();
    const auto& c = gate_.counters();
    spdlog::info("stopped after {} samples; applied {}, rejected {}, clamped {}, watchdog-zeroed ticks {}", seq_,
                 c.commands_applied(), c.commands_rejected(), c.commands_clamped(), c.watchdog_zeroed_ticks());
    if (c.status_foreign() || c.commands_foreign() || c.conflict_zeroed_ticks()) {
      spdlog::warn(
          "ignored {} SafetyStatus and {} commands from writers other than the sole matched supervisor and "
          "controller; {} ticks zeroed while a second writer was matched",
          c.status_foreign(), c.commands_foreign(), c.conflict_zeroed_ticks());
    }
  }

  // --stats-after: the numbers of --stats-json count from then on (start-up and discovery
  // excluded). Loop statistics restart; sample counts are taken as differences.
  void set_stats_after(double s) { stats_from_ns_ = s > 0 ? monotonic_ns() + static_cast<int64_t>(s * 1e9) : 0; }
  void restart_stats(PeriodicLoop& loop) {
    stats_from_ns_ = 0;
    loop.reset_stats();
    latency_.reset();
    stats_start_ns_ = monotonic_ns();
    stats_start_seq_ = seq_;
    stats_start_late_ = gate_.counters().answers_late();
    stats_start_allocs_ = tick_allocations_;
  }

  // The run's numbers for ./talus bench: closed loop (publish of sample k -> receipt of the
  // command answering k, bridge clock), tick jitter and deadlines, answers late.
  nlohmann::json run_stats() const {
    const auto& c = gate_.counters();
    const int64_t from = stats_start_ns_ > 0 ? stats_start_ns_ : start_ns_;
    const double elapsed_s = static_cast<double>(monotonic_ns() - from) * 1e-9;
    const uint64_t ticks = seq_ - stats_start_seq_;
    return {{"process", "talus-bridge"},
            {"device", cfg_.device.name},
            {"backend", backend_->name()},
            {"period_ns", cfg_.period_ns},
            {"lockstep", cfg_.lockstep},
            {"realtime",
             {{"sched_fifo", cfg_.realtime.enabled()},
              {"priority", cfg_.realtime.priority},
              {"middleware_priority", cfg_.realtime.middleware_priority},
              {"cpu", cfg_.realtime.cpu},
              {"lock_memory", cfg_.realtime.lock_memory},
              {"applied", realtime_applied}}},
            {"elapsed_s", elapsed_s},
            {"ticks", ticks},
            {"ticks_per_s", elapsed_s > 0 ? static_cast<double>(ticks) / elapsed_s : 0.0},
            {"deadline_misses", final_loop_.overruns},
            {"skipped_periods", final_loop_.skipped_periods},
            {"answers_late", c.answers_late() - stats_start_late_},
            {"tick_heap_allocations", tick_allocations_ - stats_start_allocs_},  // operator new on the tick thread
            {"commands_applied", c.commands_applied()},
            {"closed_loop", histogram_json(latency_)},
            {"tick_jitter", histogram_json(final_loop_.jitter)}};
  }

  void set_limits(double duration_s, uint64_t max_ticks) {
    duration_s_ = duration_s;
    duration_ns_ = duration_s > 0 ? static_cast<int64_t>(duration_s * 1e9) : 0;
    max_ticks_ = max_ticks;
    start_ns_ = monotonic_ns();
  }

 private:
  bool duration_over() const {
    if (max_ticks_ && seq_ >= max_ticks_) return true;
    return duration_ns_ > 0 && monotonic_ns() - start_ns_ >= duration_ns_;
  }

  // Feeds every pending command and status into the gate; true if one answers this sample.
  // Only the sole matched supervisor and controller are believed (talus/writer_id.hpp).
  bool drain() {
    bool answered = false;
    const MatchedWriters supervisors = status_reader_->matched_writers();
    const MatchedWriters controllers = command_reader_->matched_writers();
    gate_.on_writers(supervisors.count, controllers.count);
    bus::SampleMeta meta;
    while (status_reader_->take(status_, &meta)) {
      const SampleSource src = classify_source(meta.writer, supervisors);
      gate_.on_status({true, status_.state(), monotonic_ns(), src});
      if (src == SampleSource::Sole) {
        verdict_seq_ = status_.evaluated_sample_sequence_number()[cfg_.device.id == msg::DEVICE_RIGHT ? 1 : 0];
      }
    }
    while (command_reader_->take(command_, &meta)) {
      CommandInput in = command_input(command_, monotonic_ns());
      in.source = classify_source(meta.writer, controllers);
      gate_.on_command(in);
      if (in.source != SampleSource::Sole) continue;
      if (command_.sample_sequence_number() == seq_) {
        answered = true;
        answer_time_ = in.received_ns;
      }
    }
    return answered;
  }

  void maybe_heartbeat() {
    if (!heartbeat_.due()) return;  // the status text is built only when one is sent
    heartbeat_.tick(true, std::string("backend ") + backend_->name() + ", gate " + gate_name(last_.gate), seq_,
                    loop_ ? &loop_->stats() : nullptr, &latency_, cfg_.lockstep ? 0 : cfg_.period_ns);
  }

  BridgeConfig cfg_;
  std::unique_ptr<Backend> backend_;
  OutputGate gate_;
  bus::Participant participant_;
  bool no_other_bridge_;  // checked before any writer exists (refuse_if_device_taken)
  std::unique_ptr<bus::Writer<msg::SensorSample>> sample_writer_;
  HeartbeatPublisher heartbeat_;
  std::unique_ptr<bus::Reader<msg::ActuatorCommand>> command_reader_;
  std::unique_ptr<bus::Reader<msg::SafetyStatus>> status_reader_;
  msg::SensorSample sample_;
  // Reused every tick: a default-constructed contract type registers its TypeObjects (lock,
  // lookups, allocation), which has no place in the 1 kHz loop.
  msg::ActuatorCommand command_;
  msg::SafetyStatus status_;
  GateDecision last_{};
  LogThrottle gate_log_{1'000'000'000, 5};  // gate changes: 5 lines per second at most
  uint64_t seq_ = 0;
  uint64_t verdict_seq_ = 0;  // newest sample the supervisor's status covers
  uint64_t overruns_ = 0;
  int64_t answer_time_ = 0;
  LatencyHistogram latency_;
  PeriodicLoop* loop_ = nullptr;
  LoopStats final_loop_{};  // the periodic loop's statistics once it ended
  int64_t stats_from_ns_ = 0, stats_start_ns_ = 0;
  uint64_t stats_start_seq_ = 0, stats_start_late_ = 0;
  uint64_t tick_allocations_ = 0, stats_start_allocs_ = 0;

 public:
  bool realtime_applied = false;

 private:
  uint64_t lockstep_timeouts_ = 0;
  uint64_t lockstep_resends_ = 0;
  double duration_s_ = 0;
  int64_t duration_ns_ = 0;
  uint64_t max_ticks_ = 0;
  int64_t start_ns_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"talus-bridge: publishes SensorSample at 1 kHz and applies ActuatorCommand through its own safety gate"};
  CommonOptions common;
  add_common_options(app, common);
  std::string config_file, device, backend;
  double duration_s = 0;
  uint64_t ticks = 0;
  bool lockstep = false;
  std::string stats_json;
  double stats_after_s = 0;
  app.add_option("--config", config_file, "bridge configuration (default: <config-dir>/bridge.yaml)");
  app.add_option("--device", device, "device name from talus.yaml (default: bridge.yaml's)");
  app.add_option("--backend", backend, "sim-sea | sim-cable | replay | udp (default: bridge.yaml's)")
      ->check(CLI::IsMember({"sim-sea", "sim-cable", "replay", "udp"}));
  app.add_flag("--lockstep", lockstep, "advance only when the answer to the previous sample arrived");
  app.add_option("--duration", duration_s, "stop after this many seconds (wall clock)");
  app.add_option("--ticks", ticks, "stop after this many samples");
  app.add_option("--stats-json", stats_json, "write the run's loop and latency numbers to this file at exit");
  app.add_option("--stats-after", stats_after_s, "--stats-json counts from this many seconds after the start");
  return run_cli("talus-bridge", app, argc, argv, [&]() -> int {
    const SystemConfig sys = load_system(common, "talus-bridge");
    BridgeConfig cfg = load_bridge_config(config_path(common, config_file, "bridge.yaml"), sys, device, backend);
    // The hardware clamp against the controller's, the supervisor's and the drive's (issue 13.5).
    limits::enforce_current_limits(
        {cfg.file, config_path(common, "", "controller.yaml"), config_path(common, "", "safety.yaml")}, sys,
        {cfg.device.kind});
    if (lockstep) cfg.lockstep = true;
    prepare_middleware_threads(cfg.realtime);  // before the participant: its threads inherit this
    Bridge bridge(cfg, sys);
    const RealtimeOutcome rt = apply_loop_realtime(cfg.realtime);
    bridge.realtime_applied = rt.fifo && rt.complete;
    bridge.set_limits(duration_s, ticks);
    bridge.set_stats_after(stats_after_s);
    spdlog::info("device {} backend {} at {:.0f} Hz, {} mode", cfg.device.name, cfg.backend, 1e9 / cfg.period_ns,
                 cfg.lockstep            ? "lockstep"
                 : bridge.device_paced() ? "device-paced"
                                         : "realtime");
    if (cfg.lockstep) bridge.run_lockstep();
    else if (bridge.device_paced()) bridge.run_device_paced();
    else bridge.run_realtime();
    bridge.stop();
    if (!stats_json.empty()) write_json_file(stats_json, bridge.run_stats());
    return 0;
  });
}
