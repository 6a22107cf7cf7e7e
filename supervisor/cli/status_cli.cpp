// talus-status: prints the supervisor's state (first line: the state name alone, for scripts),
// then the reason, latched and active trips. Reads the transient-local SafetyStatus.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <thread>

#include "talus/bus.hpp"
#include "talus/clock.hpp"
#include "talus/process.hpp"
#include "talus/safety/names.hpp"

using namespace talus;
using namespace std::chrono_literals;

namespace {

constexpr int kNoSupervisor = 4;

void print_trip(const char* label, const msg::Trip& t) {
  char line[320];
  std::snprintf(line, sizeof(line), "  %s: %s %s: %s (value %.6g, limit %.6g, sample %llu)", label,
                safety::reason_name(t.reason()), safety::device_label(t.device_id()), t.detail().c_str(), t.value(),
                t.limit(), static_cast<unsigned long long>(t.sample_sequence_number()));
  std::cout << line << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "talus-status: print the supervisor's state (first line: BOOT|DISARMED|ARMED|TRIPPED|ESTOPPED) and its latched "
      "trips"};
  CommonOptions common;
  add_common_options(app, common);
  double timeout_s = 3.0;
  bool verbose = false;
  app.add_option("--timeout", timeout_s, "seconds to wait for a SafetyStatus (default 3)")
      ->check(CLI::Range(0.1, 600.0));
  app.add_flag("-v,--verbose", verbose, "also print the active (currently violated) conditions");
  app.footer(
      "Exit codes: 0 a supervisor answered (whatever its state), 4 no fresh SafetyStatus within --timeout, "
      "2 bad command line or configuration, 1 other error.");
  return run_cli("talus-status", app, argc, argv, [&]() -> int {
    if (common.log_level.empty()) common.log_level = "warn";
    const SystemConfig sys = load_system(common, "talus-status");
    bus::Participant participant(sys, "talus-status");
    auto reader = participant.reader(topics::safety_status());
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    msg::SafetyStatus s;
    bool have = false;
    while (std::chrono::steady_clock::now() < deadline && !shutdown_requested()) {
      if (!reader->wait(50ms)) continue;
      while (reader->take(s)) have = true;
      // Transient-local history can be a dead supervisor's last word only while its writer is
      // still known; a live one publishes at >= 100 Hz, so insist on a fresh status.
      if (have && std::llabs(realtime_ns() - s.publish_time_ns()) < 1'000'000'000) break;
      have = false;
    }
    if (!have) {
      std::cerr << "talus-status: no fresh SafetyStatus on DDS domain " << sys.domain_id << " within " << timeout_s
                << " s (is talus-supervisor running?)\n";
      return kNoSupervisor;
    }
    std::cout << safety::state_name(s.state()) << "\n";
    std::cout << "  reason: " << s.state_reason().c_str() << "\n";
    if (s.state() == msg::SAFETY_STATE_ARMED) std::cout << "  armed by: " << s.armed_by().c_str() << "\n";
    for (const auto& t : s.latched_trips()) print_trip("latched", t);
    if (verbose) {
      std::cout << "  pre-arm: " << (s.prearm_ok() ? "ok" : "not ok") << "\n";
      for (const auto& t : s.active_trips()) print_trip("active", t);
    }
    return 0;
  });
}
