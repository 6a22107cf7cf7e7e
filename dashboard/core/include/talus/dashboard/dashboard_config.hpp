#pragma once
// config/dashboard.yaml -> DashboardConfig, through the project's config loader (unknown keys,
// wrong types and out-of-range values are errors naming file:line:key).
#include <cstdint>
#include <string>

#include "talus/config.hpp"

namespace talus::dashboard {

struct DashboardConfig {
  std::string address = "127.0.0.1";  // listen address; 127.0.0.1 keeps it on this host
  int port = 8080;                    // 0: any free port (tests)
  bool tls = false;
  std::string tls_certificate;  // PEM files, relative paths from the config folder
  std::string tls_private_key;
  std::string users_file = "dashboard_users.yaml";
  std::string trials_dir = "trials";  // relative to the working directory
  std::string web_root;               // "" = the page built into the build tree
  // Login
  double session_idle_s = 1800;
  double session_max_s = 43200;
  uint32_t login_free_attempts = 3;
  double login_delay_s = 1;
  double login_delay_max_s = 60;
  // Page
  double plot_window_s = 10;
  int plot_columns = 1000;
  double frame_hz = 30;
  double health_stale_ms = 500;
  double health_max_clock_offset_ms = 5;
  // Clients
  int max_clients = 128;
  int client_queue_frames = 64;
  int client_queue_bytes = 4 * 1024 * 1024;
  int max_message_bytes = 4096;
  // Operator requests
  double request_resend_ms = 250;
  double request_timeout_ms = 3000;
  // Review
  int review_max_samples = 4'000'000;  // per series
  int csv_max_rows = 2'000'000;
};

DashboardConfig parse_dashboard_config(const config::ConfigNode& root);
DashboardConfig load_dashboard_config(const std::string& file);

}  // namespace talus::dashboard
