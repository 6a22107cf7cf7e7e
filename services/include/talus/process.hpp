#pragma once
// What every Talus process does the same way: common flags, the system configuration,
// logging, and clean shutdown on SIGINT/SIGTERM.
//
//   int main(int argc, char** argv) {
//     return talus::run_process("talus-bridge", argc, argv, [](talus::ProcessContext& ctx) { ... });
//   }
//
// Exit codes: 0 ok, 1 runtime failure, 2 bad command line or configuration (nothing was
// started: configuration is validated before any DDS or hardware activity).
#include <atomic>
#include <chrono>
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "talus/system_config.hpp"

namespace talus {

struct CommonOptions {
  std::string config_dir;   // --config-dir, default default_config_dir()
  std::string system_file;  // --system, default <config_dir>/talus.yaml
  std::string log_level;    // --log-level, default from talus.yaml
  int domain_id = -1;       // --domain, default TALUS_DOMAIN_ID or talus.yaml
  std::string rig;          // --rig, default TALUS_RIG or talus.yaml's devices
};

// Adds --config-dir, --system, --log-level, --domain, --rig to `app`.
void add_common_options(CLI::App& app, CommonOptions& opts);

// Loads talus.yaml per `opts` and configures logging. Throws config::ConfigError.
SystemConfig load_system(const CommonOptions& opts, const std::string& process_name);

// Resolves a process config path: an explicit value as given, else <config_dir>/<name>.
std::string config_path(const CommonOptions& opts, const std::string& explicit_path, const std::string& default_name);

// Sets up spdlog: "[time] [process] [level] message". Throws on an unknown level.
void init_logging(const std::string& process_name, const std::string& level);

// SIGINT/SIGTERM set a flag instead of killing the process, so loops end cleanly and
// actuators are left at zero. A second signal while stopping exits at once.
void install_shutdown_handlers();
bool shutdown_requested();
void request_shutdown();
// Sleeps up to `d`, returning early (true) if shutdown was requested.
bool sleep_or_shutdown(std::chrono::nanoseconds d);

// Called once a process's work is done and its outputs are safe (files closed, actuators at
// zero): if what is left (DDS teardown, static destructors) has not ended the process within
// `limit`, it exits with `rc` anyway, saying so. Fast DDS 2.9 teardown has been seen to hang on
// loaded hosts after the work was complete; a finished process must not linger.
void exit_if_teardown_hangs(const std::string& process_name, int rc, std::chrono::milliseconds limit);

// Parses argv with `app` and runs `body`; maps errors to exit codes and messages.
int run_cli(const std::string& process_name, CLI::App& app, int argc, char** argv, const std::function<int()>& body);

std::string hostname();

}  // namespace talus
