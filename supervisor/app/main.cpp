// talus-supervisor: limits, heartbeats, latched e-stop. Decides whether anything may move:
// publishes SafetyStatus (on every change, after every SensorSample, and at >= 100 Hz),
// SafetyEvent for each transition, OperatorResponse for each request, and its Heartbeat.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include "event_log.hpp"
#include "node.hpp"
#include "safety_config.hpp"
#include "talus/clock.hpp"
#include "talus/limits.hpp"
#include "talus/process.hpp"

using namespace talus;
using namespace talus::supervisor;

int main(int argc, char** argv) {
  CLI::App app{"talus-supervisor: the safety state machine (DISARMED, ARMED, TRIPPED, ESTOPPED); see docs/safety.md"};
  CommonOptions common;
  add_common_options(app, common);
  std::string config_file, event_log;
  app.add_option("--config", config_file, "safety configuration (default: <config-dir>/safety.yaml)");
  app.add_option("--event-log", event_log, "event log file, JSON lines (default: safety.yaml's event_log)");
  app.footer(
      "Exit codes: 0 stopped cleanly (an ARMED state is disarmed first), 1 runtime failure, "
      "2 bad command line, configuration or event log path (nothing started).");
  return run_cli("talus-supervisor", app, argc, argv, [&]() -> int {
    const SystemConfig sys = load_system(common, "talus-supervisor");
    SafetyConfig cfg = load_safety_config(config_path(common, config_file, "safety.yaml"), sys);
    // Its current limits against the controller's, the bridge's and the drive's (issue 13.5).
    limits::enforce_current_limits(
        {config_path(common, "", "bridge.yaml"), config_path(common, "", "controller.yaml"), cfg.file}, sys);
    if (!event_log.empty()) cfg.event_log = event_log;
    cfg.params.own_pid = static_cast<uint32_t>(getpid());
    cfg.params.own_host = hostname().substr(0, 64);
    prepare_middleware_threads(cfg.realtime);  // before the participant: its threads inherit this
    const RestoreResult restored = restore_from_log(cfg.event_log, realtime_ns(), cfg.params);
    EventLog log(cfg.event_log);
    if (restored.unclean_end && cfg.restart_delay_ns > 0) {
      // The others still hold the dead run's DDS participant until its lease ends; joining
      // before that, on the same shared-memory port, the new participant may hear nothing
      // (Fast DDS SHM transport). Nothing can move meanwhile: the bridge's dead-man holds zero.
      spdlog::warn("previous run ended uncleanly; joining DDS in {:.1f} s (its participant lease)",
                   cfg.restart_delay_ns * 1e-9);
      if (sleep_or_shutdown(std::chrono::nanoseconds(cfg.restart_delay_ns))) return 0;
    }
    SupervisorNode node(sys, cfg, log, restored);
    apply_loop_realtime(cfg.realtime);  // the verdict thread (node.run), above the DDS threads
    spdlog::info("supervising {} device(s) at {:.0f} Hz, {} required process(es); config {}", sys.devices.size(),
                 cfg.tick_hz, cfg.params.required.size(), cfg.file);
    return node.run();
  });
}
