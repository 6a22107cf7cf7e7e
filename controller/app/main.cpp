// talus-controller: runs the control law of one orthosis. Each SensorSample is answered at once
// with an ActuatorCommand carrying its sequence number, and a ControllerState. Output is zero
// unless the supervisor's status is ARMED; a law fault drops to zero and says why.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

#include "controller_config.hpp"
#include "device_controller.hpp"
#include "device_law.hpp"
#include "law_requests.hpp"
#include "talus/bus.hpp"
#include "talus/clock.hpp"
#include "talus/deferred_writer.hpp"
#include "talus/heap_count.hpp"
#include "talus/heartbeat.hpp"
#include "talus/histogram.hpp"
#include "talus/limits.hpp"
#include "talus/process.hpp"
#include "talus/run_stats.hpp"

using namespace talus;
using namespace talus::controller;

namespace {

// A ControllerState with every bounded sequence at its bound (the ring's slots start as it).
msg::ControllerState widest_state() {
  msg::ControllerState s;
  s.adaptive_estimates().resize(16);  // sequence<double, 16> (ControllerState.idl)
  return s;
}

class Controller {
 public:
  Controller(const ControllerConfig& cfg, const SystemConfig& sys)
      : cfg_(cfg),
        law_(cfg_, cfg.law),
        participant_(sys, "talus-controller-" + cfg.device.name),
        samples_(participant_.reader(topics::sensor_sample(cfg.device.id))),
        status_(participant_.reader(topics::safety_status())),
        requests_(participant_.reader(topics::operator_request())),
        responses_(participant_.reader(topics::operator_response())),
        commands_(participant_.writer(topics::actuator_command(cfg.device.id))),
        // ControllerState is reliable telemetry: written from its own thread, never from the
        // answer (talus/deferred_writer.hpp). 1 s of samples may queue; one write per 5 ms.
        states_(participant_.writer(topics::controller_state(cfg.device.id)), 1000, widest_state(),
                std::chrono::milliseconds(5)),
        heartbeat_(participant_, msg::ROLE_CONTROLLER, cfg.device.name) {
    if (!cfg.follow_supervisor)
      spdlog::warn("follow_supervisor is OFF: the law runs without an ARMED status. TEST ONLY.");
  }

  void run(double duration_s) {
    const int64_t end = duration_s > 0 ? monotonic_ns() + static_cast<int64_t>(duration_s * 1e9) : 0;
    while (!shutdown_requested() && (end == 0 || monotonic_ns() < end)) {
      const uint64_t allocs_before = thread_heap_allocations();
      poll_status_and_requests();
      if (samples_->wait(std::chrono::milliseconds(100))) {
        // Answer only the newest sample; older ones queued behind it are already too late.
        bool got = false;
        while (samples_->take(sample_)) got = true;
        if (got) on_sample();
      }
      answer_allocations_ += thread_heap_allocations() - allocs_before;  // the heartbeat (10 Hz) is not the answer
      if (stats_from_ns_ > 0 && monotonic_ns() >= stats_from_ns_) {
        stats_from_ns_ = 0;
        stats_start_answers_ = commands_sent_;
        stats_start_allocs_ = answer_allocations_;
      }
      maybe_heartbeat();
    }
  }

  // --stats-after: --stats-json counts from this many seconds after the start (start-up,
  // discovery and arming excluded).
  void set_stats_after(double s) { stats_from_ns_ = s > 0 ? monotonic_ns() + static_cast<int64_t>(s * 1e9) : 0; }
  nlohmann::json run_stats() const {
    return {{"process", "talus-controller"},
            {"answers", commands_sent_ - stats_start_answers_},
            {"answer_heap_allocations", answer_allocations_ - stats_start_allocs_},  // operator new, loop thread
            {"states_not_published", states_.refused()},  // the ControllerState ring was full
            {"latency", histogram_json(latency_)},
            {"compute", histogram_json(compute_)}};
  }

 private:
  void poll_status_and_requests() {
    // Motion follows the sole matched supervisor only: with a second SafetyStatus writer on the
    // domain nobody can tell which speaks for the system (talus/writer_id.hpp).
    const MatchedWriters supervisors = status_->matched_writers();
    bus::SampleMeta meta;
    while (status_->take(status_msg_, &meta)) {
      if (classify_source(meta.writer, supervisors) == SampleSource::Sole) {
        armed_now_ = status_msg_.state() == msg::SAFETY_STATE_ARMED;
      }
    }
    if (supervisors.count > 1) armed_now_ = false;
    // SELECT_LAW: held until the supervisor accepts it (law_requests.hpp); answers count only
    // from the sole OperatorResponse writer, as the status does.
    const int64_t now = monotonic_ns();
    msg::OperatorRequest& r = request_msg_;
    while (requests_->take(r)) {
      if (r.command() != msg::OPERATOR_SELECT_LAW || r.device_id() != cfg_.device.id) continue;
      if (const auto law =
              law_requests_.on_request(r.request_id(), {r.origin().c_str(), r.origin().size()}, r.law(), now))
        select_law(*law);
    }
    const MatchedWriters answerers = responses_->matched_writers();
    msg::OperatorResponse& a = response_msg_;
    while (responses_->take(a, &meta)) {
      if (a.command() != msg::OPERATOR_SELECT_LAW) continue;
      if (classify_source(meta.writer, answerers) != SampleSource::Sole) {
        spdlog::warn("a SELECT_LAW answer from a second OperatorResponse writer is ignored: no law change");
        continue;
      }
      if (const auto law =
              law_requests_.on_response(a.request_id(), {a.origin().c_str(), a.origin().size()}, a.accepted(), now))
        select_law(*law);
    }
  }

  // Only between trials: the supervisor refuses SELECT_LAW while ARMED; this is the second layer.
  void select_law(msg::ControlLaw law) {
    if (motion_enabled()) {
      spdlog::warn("law change to {} refused: the system is armed", law_name(law));
      return;
    }
    const bool cable = cfg_.device.kind == msg::DEVICE_KIND_CABLE;
    const bool fits =
        cable ? law == msg::LAW_SWITCHED_CABLE : (law == msg::LAW_ADAPTIVE_BACKSTEPPING || law == msg::LAW_PID);
    if (!fits) {
      spdlog::warn("law {} does not fit device {}", law_name(law), cfg_.device.name);
      return;
    }
    law_.select(law);
    spdlog::info("law selected (accepted by the supervisor): {}", law_name(law));
  }

  bool motion_enabled() const { return armed_now_ || !cfg_.follow_supervisor; }

  void on_sample() {
    if (commands_sent_ > 0 && sample_.sequence_number() == command_msg_.sample_sequence_number() &&
        sample_.hw_time_ns() == command_msg_.sample_hw_time_ns()) {
      // The same sample again (a lockstep bridge re-publishes one it got no answer to): the
      // same answer again; stepping the law twice on one sample would advance its state. If
      // motion was withdrawn (or the law faulted) meanwhile, the repeat carries zero.
      if (!motion_enabled() || law_.faulted()) {
        Answer zero;  // LawOutput{}: zero current, force and torque
        zero.mode = law_.faulted() ? msg::MODE_FAULT : msg::MODE_ZERO_OUTPUT;
        fill_answer(cfg_.device.id, sample_, command_msg_.sequence_number(), law_.law(), zero, law_.fault_reason(),
                    realtime_ns(), command_msg_, state_msg_);  // state_msg_ is not re-published
      }
      command_msg_.publish_time_ns(realtime_ns());
      commands_->write(command_msg_);
      return;
    }
    const int64_t t0 = monotonic_ns();
    const bool enabled = motion_enabled();
    if (enabled && !was_enabled_) {
      spdlog::info("motion enabled: {} law starts from the measured state, current ramps in over {:.0f} ms",
                   law_name(law_.law()), cfg_.output.arming_ramp_s * 1e3);
      guard_ticks_at_arming_ = law_.spring_guard_ticks();
    }
    if (!enabled && was_enabled_ && law_.spring_guard_ticks() > guard_ticks_at_arming_) {
      spdlog::info("motion withdrawn: the spring guard held the current on {} samples of this arming",
                   law_.spring_guard_ticks() - guard_ticks_at_arming_);
    }
    was_enabled_ = enabled;

    msg::ControllerState& st = state_msg_;
    const Answer a = law_.answer(sample_, enabled, st);
    if (a.newly_faulted)
      spdlog::error("law fault: {}; output forced to zero until the next arming", law_.fault_reason());
    const int64_t compute = monotonic_ns() - t0;

    msg::ActuatorCommand& c = command_msg_;
    fill_answer(cfg_.device.id, sample_, ++commands_sent_, law_.law(), a, law_.fault_reason(), realtime_ns(), c, st);
    c.compute_time_ns(compute);
    commands_->write(c);
    latency_.record(c.publish_time_ns() - sample_.publish_time_ns());
    compute_.record(compute);
    states_.write(st);
  }

  void maybe_heartbeat() {
    if (!heartbeat_.due()) return;  // the status text is built only when one is sent
    std::string text = law_.faulted() ? "law fault: " + law_.fault_reason()
                                      : std::string("law ") + law_name(law_.law()) + ", compute p99 " +
                                            std::to_string(compute_.percentile(99) / 1000) + " us";
    if (law_.spring_guard_ticks() > 0)
      text += ", spring guard " + std::to_string(law_.spring_guard_ticks()) + " samples";
    heartbeat_.tick(!law_.faulted(), text, commands_sent_, nullptr, &latency_);
  }

  ControllerConfig cfg_;
  DeviceController law_;
  bus::Participant participant_;
  std::unique_ptr<bus::Reader<msg::SensorSample>> samples_;
  std::unique_ptr<bus::Reader<msg::SafetyStatus>> status_;
  std::unique_ptr<bus::Reader<msg::OperatorRequest>> requests_;
  std::unique_ptr<bus::Reader<msg::OperatorResponse>> responses_;
  LawRequests law_requests_;
  std::unique_ptr<bus::Writer<msg::ActuatorCommand>> commands_;
  bus::DeferredWriter<msg::ControllerState> states_;
  HeartbeatPublisher heartbeat_;
  msg::SensorSample sample_;
  // Reused every sample: a default-constructed contract type registers its TypeObjects (lock,
  // lookups, allocation), which has no place in the per-sample path.
  msg::SafetyStatus status_msg_;
  msg::OperatorRequest request_msg_;
  msg::OperatorResponse response_msg_;
  msg::ControllerState state_msg_;
  msg::ActuatorCommand command_msg_;
  bool armed_now_ = false, was_enabled_ = false;
  uint64_t commands_sent_ = 0;
  uint64_t guard_ticks_at_arming_ = 0;  // DeviceController::spring_guard_ticks() when motion was last enabled
  LatencyHistogram latency_, compute_;
  int64_t stats_from_ns_ = 0;
  uint64_t answer_allocations_ = 0, stats_start_answers_ = 0, stats_start_allocs_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"talus-controller: runs the control law, answering every SensorSample with an ActuatorCommand"};
  CommonOptions common;
  add_common_options(app, common);
  std::string config_file, device, law;
  double duration_s = 0, stats_after_s = 0;
  std::string stats_json;
  app.add_option("--config", config_file, "controller configuration (default: <config-dir>/controller.yaml)");
  app.add_option("--device", device, "device name from talus.yaml (default: controller.yaml's)");
  app.add_option("--law", law, "adaptive | pid | switched-cable (default: controller.yaml's)")
      ->check(CLI::IsMember({"adaptive", "pid", "switched-cable"}));
  app.add_option("--duration", duration_s, "stop after this many seconds");
  app.add_option("--stats-json", stats_json,
                 "write the run's answer numbers (allocations, latency) to this file at exit");
  app.add_option("--stats-after", stats_after_s, "--stats-json counts from this many seconds after the start");
  return run_cli("talus-controller", app, argc, argv, [&]() -> int {
    const SystemConfig sys = load_system(common, "talus-controller");
    const ControllerConfig cfg =
        load_controller_config(config_path(common, config_file, "controller.yaml"), sys, device, law);
    // The law's saturation against the supervisor's, the bridge's and the drive's (issue 13.5).
    limits::enforce_current_limits(
        {config_path(common, "", "bridge.yaml"), cfg.file, config_path(common, "", "safety.yaml")}, sys,
        {cfg.device.kind});
    prepare_middleware_threads(cfg.realtime);  // before the participant: its threads inherit this
    Controller controller(cfg, sys);
    apply_loop_realtime(cfg.realtime);  // the thread that answers every sample
    spdlog::info("device {} law {}", cfg.device.name, law_name(cfg.law));
    if (cfg.reference.plan.enabled && cfg.device.kind != msg::DEVICE_KIND_CABLE) {
      spdlog::info(
          "stride plan {}: made for a {:.4f} s stride, applies within {:.0f} % of it once the learned phase has "
          "settled ({} harmonics)",
          cfg.reference.plan_file, cfg.reference.plan.period_s, 100 * cfg.reference.plan_period_tolerance,
          cfg.reference.plan.harmonics);
      // A plan with headroom wants the phase model to resolve its heel force (docs/controllers.md,
      // "Where the laws saturate, and a plan with headroom"): say how much of it the prior uses.
      const int force_terms = static_cast<int>(cfg.reference.plan_heel_force_mps2.size() / 2);
      if (cfg.law == msg::LAW_ADAPTIVE_BACKSTEPPING && force_terms > 0)
        spdlog::info("stride plan heel force: the adaptive phase model's prior on {} of its {} harmonics",
                     std::min(force_terms, cfg.adaptive.phase_model.harmonics), force_terms);
    }
    controller.set_stats_after(stats_after_s);
    controller.run(duration_s);
    if (!stats_json.empty()) write_json_file(stats_json, controller.run_stats());
    return 0;
  });
}
