#include "talus/process.hpp"

#include <unistd.h>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <thread>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "talus/config.hpp"

namespace talus {
namespace {
std::atomic<bool> g_shutdown{false};

void on_signal(int) {
  if (g_shutdown.exchange(true)) _exit(130);  // second signal: the user insists
}
}  // namespace

void add_common_options(CLI::App& app, CommonOptions& opts) {
  app.add_option(
      "--config-dir", opts.config_dir,
      "folder with talus.yaml and the process configs (default: TALUS_CONFIG_DIR or the source tree's config/)");
  app.add_option("--system", opts.system_file, "system configuration (default: <config-dir>/talus.yaml)");
  app.add_option("--log-level", opts.log_level, "trace|debug|info|warn|error|critical|off (default: from talus.yaml)");
  app.add_option("--domain", opts.domain_id, "DDS domain id 0..232 (default: TALUS_DOMAIN_ID or talus.yaml)")
      ->check(CLI::Range(0, 232));
  app.add_option("--rig", opts.rig,
                 "rig profile: config/rigs/<name>.yaml replaces talus.yaml's devices (default: TALUS_RIG, else none)");
}

std::string config_path(const CommonOptions& opts, const std::string& explicit_path, const std::string& default_name) {
  if (!explicit_path.empty()) return explicit_path;
  const std::string dir = opts.config_dir.empty() ? default_config_dir() : opts.config_dir;
  return dir + "/" + default_name;
}

SystemConfig load_system(const CommonOptions& opts, const std::string& process_name) {
  const std::string file = opts.system_file.empty() ? config_path(opts, "", "talus.yaml") : opts.system_file;
  SystemConfig sys = load_system_config(file, opts.domain_id, opts.rig);
  init_logging(process_name, opts.log_level.empty() ? sys.log_level : opts.log_level);
  return sys;
}

void init_logging(const std::string& process_name, const std::string& level) {
  const auto lvl = spdlog::level::from_str(level);
  if (lvl == spdlog::level::off && level != "off") {
    throw config::ConfigError("log level '" + level + "' is not one of trace, debug, info, warn, error, critical, off");
  }
  auto logger = spdlog::stderr_color_mt(process_name);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  logger->set_level(lvl);
  spdlog::set_default_logger(logger);
}

void install_shutdown_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool shutdown_requested() { return g_shutdown.load(std::memory_order_relaxed); }
void request_shutdown() { g_shutdown = true; }

bool sleep_or_shutdown(std::chrono::nanoseconds d) {
  const auto end = std::chrono::steady_clock::now() + d;
  while (!shutdown_requested()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= end) return false;
    std::this_thread::sleep_for(std::min<std::chrono::nanoseconds>(end - now, std::chrono::milliseconds(20)));
  }
  return true;
}

int run_cli(const std::string& process_name, CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);  // prints help or the usage error; 0 for --help, non-zero otherwise
  }
  install_shutdown_handlers();
  try {
    return body();
  } catch (const config::ConfigError& e) {
    std::cerr << process_name << ": configuration error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << process_name << ": error: " << e.what() << "\n";
    return 1;
  }
}

void exit_if_teardown_hangs(const std::string& process_name, int rc, std::chrono::milliseconds limit) {
  std::thread([process_name, rc, limit] {
    std::this_thread::sleep_for(limit);
    std::fprintf(stderr, "%s: shutdown did not finish within %lld ms after the work was done; exiting with %d\n",
                 process_name.c_str(), static_cast<long long>(limit.count()), rc);
    std::fflush(stderr);
    std::_Exit(rc);
  }).detach();
}

std::string hostname() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof(buf) - 1) != 0) return "unknown";
  return buf;
}

}  // namespace talus
