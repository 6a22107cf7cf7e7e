#include "event_log.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "talus/config.hpp"
#include "talus/safety/names.hpp"

namespace talus::supervisor {
namespace fs = std::filesystem;
using nlohmann::json;

EventLog::EventLog(const std::string& path) : path_(path) {
  const fs::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
  if (ec)
    throw config::ConfigError("event log " + path + ": cannot create folder " + p.parent_path().string() + ": " +
                              ec.message());
  fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw config::ConfigError("event log " + path + ": cannot open for appending: " + std::strerror(errno));
}

EventLog::~EventLog() {
  if (fd_ >= 0) ::close(fd_);
}

bool EventLog::append(const json& record, bool durable) {
  const std::string line = record.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
  const ssize_t n = ::write(fd_, line.data(), line.size());
  if (n != static_cast<ssize_t>(line.size())) {
    error_ = std::string("write to ") + path_ + ": " + (n < 0 ? std::strerror(errno) : "short write");
    return false;
  }
  if (durable && ::fsync(fd_) != 0 && errno != EINVAL) {  // EINVAL: a special file that cannot sync
    error_ = std::string("fsync of ") + path_ + ": " + std::strerror(errno);
    return false;
  }
  error_.clear();
  return true;
}

json trip_to_json(const safety::Trip& t) {
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };  // JSON has no NaN
  return json{{"reason", safety::reason_name(t.reason)},
              {"device", safety::device_label(t.device_id)},
              {"value", num(t.value)},
              {"limit", num(t.limit)},
              {"time_ns", t.time_ns},
              {"sample_seq", t.sample_sequence_number},
              {"detail", t.detail.data()}};
}

safety::Trip trip_from_json(const json& j) {
  safety::Trip t;
  const auto reason = safety::parse_reason(j.at("reason").get<std::string>());
  if (!reason) throw json::other_error::create(501, "unknown trip reason", &j);
  t.reason = *reason;
  t.device_id = j.at("device").get<std::string>() == "right" ? msg::DEVICE_RIGHT : msg::DEVICE_LEFT;
  t.value = j.at("value").is_null() ? NAN : j.at("value").get<double>();
  t.limit = j.at("limit").is_null() ? NAN : j.at("limit").get<double>();
  t.time_ns = j.at("time_ns").get<int64_t>();
  t.sample_sequence_number = j.at("sample_seq").get<uint64_t>();
  std::snprintf(t.detail.data(), t.detail.size(), "%s", j.at("detail").get<std::string>().c_str());
  return t;
}

json latched_to_json(const safety::LatchedList& l) {
  json a = json::array();
  for (const auto& t : l) a.push_back(trip_to_json(t));
  return a;
}

RestoreResult restore_from_log(const std::string& path, int64_t real_ns, const safety::SupervisorParams& params) {
  RestoreResult r;
  r.restored.state = msg::SAFETY_STATE_DISARMED;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    r.note = "no event log yet (" + path + ")";
    return r;
  }
  if (!S_ISREG(st.st_mode)) {
    r.note = path + " is not a regular file: nothing to restore";
    return r;
  }
  if (st.st_size == 0) {
    r.note = "event log " + path + " is empty";
    return r;
  }
  // Only the tail matters; a log of many trials can be long.
  std::ifstream in(path, std::ios::binary);
  const std::streamoff tail = 256 * 1024;
  if (st.st_size > tail) in.seekg(st.st_size - tail);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  if (st.st_size > tail && !lines.empty()) lines.erase(lines.begin());  // partial first line

  auto lost = [&](const std::string& why) {
    r.unclean_end = true;
    r.restored.state = msg::SAFETY_STATE_ESTOPPED;
    r.restored.latched.clear();
    r.restored.latched.add(
        safety::make_trip(msg::TRIP_SUPERVISOR_LOST, msg::DEVICE_LEFT, 0.0, 0.0, real_ns, 0, "%.90s", why.c_str()));
    r.note = why;
  };
  std::size_t skipped = 0;
  for (auto it = lines.rbegin(); it != lines.rend(); ++it) {
    if (it->empty()) continue;
    json j;
    try {
      j = json::parse(*it);
      const auto state = safety::parse_state(j.at("state").get<std::string>());
      if (!state) throw json::other_error::create(501, "unknown state", &j);
      const std::string kind = j.at("kind").get<std::string>();
      safety::LatchedList latched;
      for (const auto& t : j.at("latched")) latched.add(trip_from_json(t));
      const std::string when = std::to_string(j.value("time_ns", int64_t{0}));
      r.unclean_end = kind != "stop";
      if (*state == msg::SAFETY_STATE_TRIPPED || *state == msg::SAFETY_STATE_ESTOPPED) {
        r.restored.state = *state;
        r.restored.latched = latched;
        if (latched.empty())
          lost("previous run ended " + std::string(safety::state_name(*state)) + " without a recorded cause");
        else
          r.note = "previous run ended " + std::string(safety::state_name(*state)) + " (" + kind + " record at " +
                   when + ")";
      } else if (*state == msg::SAFETY_STATE_ARMED && kind != "stop") {
        lost("supervisor lost while ARMED: previous run's last record (" + kind + " at " + when +
             ") has no stop after it");
      } else {
        r.note = "previous run ended " + std::string(safety::state_name(*state)) + " (" + kind + " record)";
      }
      if (kind == "stop" && j.contains("thermal")) {
        const double down_s = std::max(0.0, (real_ns - j.at("time_ns").get<int64_t>()) * 1e-9);
        for (int d = 0; d < 2; ++d) {
          const char* name = d == 0 ? "left" : "right";
          const double tau = params.limits_for(params.devices[d].kind).thermal.time_constant_s;
          const double x = j.at("thermal").value(name, 0.0);
          r.restored.thermal_load[d] = x * std::exp(-down_s / tau);
        }
        r.restored.thermal_known = true;
        r.note += "; winding load restored (" + std::to_string(down_s) + " s of cooling)";
      }
      if (skipped) r.note += "; skipped " + std::to_string(skipped) + " unreadable trailing line(s)";
      return r;
    } catch (const json::exception&) {
      ++skipped;  // a line cut off by a crash; the record before it still tells the state
    }
  }
  lost("event log " + path + " has no readable record: state of the previous run unknown");
  return r;
}

}  // namespace talus::supervisor
