// talus-arm | talus-disarm | talus-reset | talus-estop: one OperatorRequest to the supervisor,
// then wait for its OperatorResponse (matched by request_id and origin). Built once per command
// with TALUS_OPERATOR_COMMAND set (supervisor/cli/CMakeLists.txt).
#include <pwd.h>
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <string_view>
#include <thread>

#include "talus/bus.hpp"
#include "talus/clock.hpp"
#include "talus/process.hpp"
#include "talus/safety/names.hpp"

#ifndef TALUS_OPERATOR_COMMAND
#error "define TALUS_OPERATOR_COMMAND (ARM, DISARM, RESET or ESTOP)"
#endif
#define TALUS_STR2(x) #x
#define TALUS_STR(x) TALUS_STR2(x)

using namespace talus;
using namespace std::chrono_literals;

namespace {

// Exit codes a script can tell apart.
constexpr int kAccepted = 0;
constexpr int kRefused = 3;
constexpr int kNoSupervisor = 4;

std::string default_operator() {
  if (const char* u = std::getenv("USER"); u && *u) return u;
  if (const passwd* pw = getpwuid(getuid())) return pw->pw_name;
  return "";
}

struct CommandInfo {
  msg::OperatorCommand command;
  const char* tool;
  const char* summary;
};

constexpr CommandInfo info() {
  constexpr std::string_view c = TALUS_STR(TALUS_OPERATOR_COMMAND);
  if (c == "ARM")
    return {msg::OPERATOR_ARM, "talus-arm",
            "ask the supervisor to arm (motion permitted once every pre-arm check passes)"};
  if (c == "DISARM")
    return {msg::OPERATOR_DISARM, "talus-disarm", "ask the supervisor to disarm (motor output to zero)"};
  if (c == "RESET")
    return {msg::OPERATOR_RESET, "talus-reset",
            "clear a latched TRIPPED/ESTOPPED state once its cause has cleared (back to DISARMED)"};
  return {msg::OPERATOR_ESTOP, "talus-estop", "e-stop: latched ESTOPPED, motor output to zero (never refused)"};
}

}  // namespace

int main(int argc, char** argv) {
  constexpr CommandInfo ci = info();
  CLI::App app{std::string(ci.tool) + ": " + ci.summary};
  CommonOptions common;
  add_common_options(app, common);
  std::string operator_id = default_operator();
  std::string reason;
  double timeout_s = 5.0;
  app.add_option("--operator", operator_id, "operator identity recorded with the request (default: $USER)");
  app.add_option("--reason", reason, "why, recorded in the event log (up to 128 characters)");
  app.add_option("--timeout", timeout_s, "seconds to wait for the supervisor's answer (default 5)")
      ->check(CLI::Range(0.1, 600.0));
  app.footer(
      "Exit codes: 0 accepted, 3 refused (the supervisor's reason on stderr), 4 no supervisor answered "
      "within --timeout, 2 bad command line or configuration, 1 other error.");
  return run_cli(ci.tool, app, argc, argv, [&]() -> int {
    if (common.log_level.empty()) common.log_level = "warn";
    const SystemConfig sys = load_system(common, ci.tool);
    if (operator_id.empty()) throw config::ConfigError("no operator identity: pass --operator NAME (or set USER)");
    bus::Participant participant(sys, ci.tool);
    auto writer = participant.writer(topics::operator_request());
    auto reader = participant.reader(topics::operator_response());

    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    auto timed_out = [&] { return std::chrono::steady_clock::now() >= deadline; };
    // The request topic is volatile: wait until a supervisor can hear it (its response writer
    // is the one only a supervisor has).
    while (!(writer->status().matched > 0 && reader->status().matched > 0)) {
      if (timed_out() || shutdown_requested()) {
        std::cerr << ci.tool << ": no supervisor found on DDS domain " << sys.domain_id << " within " << timeout_s
                  << " s\n";
        return kNoSupervisor;
      }
      std::this_thread::sleep_for(10ms);
    }

    msg::OperatorRequest req;
    req.request_id(static_cast<uint64_t>(realtime_ns()));
    req.command(ci.command);
    req.operator_id(operator_id.substr(0, 64));
    req.origin(("cli:" + std::to_string(getpid()) + "@" + hostname()).substr(0, 64));
    req.reason(reason.substr(0, 128));
    // Resent (same id) until answered: the supervisor answers a retransmission with the same
    // response and never applies a request twice.
    auto last_send = std::chrono::steady_clock::now() - 1h;
    msg::OperatorResponse resp;
    while (!timed_out() && !shutdown_requested()) {
      if (std::chrono::steady_clock::now() - last_send > 500ms) {
        req.publish_time_ns(realtime_ns());
        writer->write(req);
        last_send = std::chrono::steady_clock::now();
      }
      reader->wait(50ms);
      while (reader->take(resp)) {
        if (resp.request_id() != req.request_id() || resp.origin() != req.origin()) continue;  // someone else's
        const char* state = safety::state_name(resp.resulting_state());
        if (resp.accepted()) {
          std::cout << "accepted: " << state
                    << (resp.reason().size() ? " (" + std::string(resp.reason().c_str()) + ")" : "") << "\n";
          return kAccepted;
        }
        std::cerr << ci.tool << ": refused (" << state << "): " << resp.reason().c_str() << "\n";
        return kRefused;
      }
    }
    std::cerr << ci.tool << ": no answer from the supervisor within " << timeout_s << " s\n";
    return kNoSupervisor;
  });
}
