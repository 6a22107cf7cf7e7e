#include "talus/dashboard/dashboard_config.hpp"

namespace talus::dashboard {

using config::ConfigNode;
using config::Range;

DashboardConfig parse_dashboard_config(const ConfigNode& root) {
  DashboardConfig c;
  const ConfigNode d = root.child("dashboard");
  if (auto l = d.optional_child("listen")) {
    c.address = l->optional<std::string>("address", c.address);
    c.port = l->optional<int>("port", c.port, Range<int>{0, 65535});
  }
  if (auto t = d.optional_child("tls")) {
    c.tls = t->optional<bool>("enabled", c.tls);
    c.tls_certificate = t->optional<std::string>("certificate", c.tls_certificate);
    c.tls_private_key = t->optional<std::string>("private_key", c.tls_private_key);
    if (c.tls && c.tls_certificate.empty()) t->fail("certificate", "TLS is enabled but no certificate file is given");
    if (c.tls && c.tls_private_key.empty()) t->fail("private_key", "TLS is enabled but no private key file is given");
  }
  c.users_file = d.optional<std::string>("users_file", c.users_file);
  c.trials_dir = d.optional<std::string>("trials_dir", c.trials_dir);
  c.web_root = d.optional<std::string>("web_root", c.web_root);
  if (auto l = d.optional_child("login")) {
    c.session_idle_s = l->optional<double>("session_idle_s", c.session_idle_s, Range<double>{10, 86400});
    c.session_max_s = l->optional<double>("session_max_s", c.session_max_s, Range<double>{10, 7 * 86400});
    c.login_free_attempts =
        l->optional<unsigned long>("free_attempts", c.login_free_attempts, Range<unsigned long>{1, 20});
    c.login_delay_s = l->optional<double>("delay_s", c.login_delay_s, Range<double>{0.1, 60});
    c.login_delay_max_s = l->optional<double>("delay_max_s", c.login_delay_max_s, Range<double>{0.1, 3600});
  }
  if (auto p = d.optional_child("plot")) {
    c.plot_window_s = p->optional<double>("window_s", c.plot_window_s, Range<double>{1, 120});
    c.plot_columns = p->optional<int>("columns", c.plot_columns, Range<int>{100, 4000});
    c.frame_hz = p->optional<double>("frame_hz", c.frame_hz, Range<double>{1, 120});
  }
  if (auto h = d.optional_child("health")) {
    c.health_stale_ms = h->optional<double>("stale_ms", c.health_stale_ms, Range<double>{150, 10000});
    c.health_max_clock_offset_ms =
        h->optional<double>("max_clock_offset_ms", c.health_max_clock_offset_ms, Range<double>{0.01, 10000});
  }
  if (auto cl = d.optional_child("clients")) {
    c.max_clients = cl->optional<int>("max", c.max_clients, Range<int>{1, 1024});
    c.client_queue_frames = cl->optional<int>("queue_frames", c.client_queue_frames, Range<int>{8, 4096});
    c.client_queue_bytes = cl->optional<int>("queue_bytes", c.client_queue_bytes, Range<int>{65536, 256 * 1024 * 1024});
    c.max_message_bytes = cl->optional<int>("max_message_bytes", c.max_message_bytes, Range<int>{256, 65536});
  }
  if (auto r = d.optional_child("requests")) {
    c.request_resend_ms = r->optional<double>("resend_ms", c.request_resend_ms, Range<double>{10, 5000});
    c.request_timeout_ms = r->optional<double>("timeout_ms", c.request_timeout_ms, Range<double>{100, 60000});
  }
  if (auto r = d.optional_child("review")) {
    c.review_max_samples = r->optional<int>("max_samples", c.review_max_samples, Range<int>{1000, 100'000'000});
    c.csv_max_rows = r->optional<int>("csv_max_rows", c.csv_max_rows, Range<int>{1000, 100'000'000});
  }
  root.finish();
  return c;
}

DashboardConfig load_dashboard_config(const std::string& file) {
  return parse_dashboard_config(ConfigNode::load_file(file));
}

}  // namespace talus::dashboard
