#include "talus/dashboard/trial.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "talus/mcap/contracts.hpp"
#include "talus/mcap/reader.hpp"
#include "talus/safety/names.hpp"
#include "talus/topics.hpp"
#include "talus/wire.hpp"

namespace talus::dashboard {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<TrialFile> list_trials(const std::string& root, std::size_t max_files) {
  std::vector<TrialFile> out;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return out;
  fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    if (it.depth() > 3) {
      it.disable_recursion_pending();
      continue;
    }
    const auto& e = *it;
    if (!e.is_regular_file(ec) || e.path().extension() != ".mcap") continue;
    TrialFile f;
    f.path = fs::relative(e.path(), root, ec).generic_string();
    f.bytes = e.file_size(ec);
    struct stat st {};
    f.mtime_s = ::stat(e.path().c_str(), &st) == 0 ? static_cast<int64_t>(st.st_mtime) : 0;  // Unix time
    out.push_back(f);
    if (out.size() >= 4 * max_files) break;
  }
  std::sort(out.begin(), out.end(), [](const TrialFile& a, const TrialFile& b) {
    return a.mtime_s != b.mtime_s ? a.mtime_s > b.mtime_s : a.path < b.path;
  });
  if (out.size() > max_files) out.resize(max_files);
  return out;
}

std::string resolve_trial(const std::string& root, const std::string& relative) {
  if (relative.empty() || relative.size() > 512 || relative.front() == '/') return {};
  const fs::path rel(relative);
  for (const auto& part : rel) {
    if (part == ".." || part == ".") return {};
  }
  if (rel.extension() != ".mcap") return {};
  std::error_code ec;
  const fs::path base = fs::canonical(root, ec);
  if (ec) return {};
  const fs::path full = fs::canonical(base / rel, ec);
  if (ec || !fs::is_regular_file(full, ec)) return {};
  const auto b = base.generic_string() + "/";
  if (full.generic_string().compare(0, b.size(), b) != 0) return {};
  return full.string();
}

namespace {
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
}  // namespace

std::unique_ptr<Trial> Trial::load(const std::string& path, const std::string& name, std::size_t max_samples) {
  auto tr = std::make_unique<Trial>();
  tr->name_ = name;
  mcap::ReadOptions ro;
  ro.allow_truncated = true;
  mcap::McapReader reader(path, ro);
  if (reader.truncated()) tr->truncation_ = reader.truncation();
  for (const auto& m : reader.metadata()) {
    if (m.name == "config") continue;  // whole files: not for the page
    tr->metadata_[m.name] = m.metadata;
  }
  std::set<std::string> wanted;
  for (auto d : {msg::DEVICE_LEFT, msg::DEVICE_RIGHT}) {
    wanted.insert(topics::sensor_sample(d).name);
    wanted.insert(topics::controller_state(d).name);
  }
  wanted.insert(topics::safety_event().name);
  auto cursor = reader.messages(wanted);
  mcap::MessageView m;
  msg::SensorSample s;
  msg::ControllerState st;
  msg::SafetyEvent ev;
  const std::string ss_type = wire::type_name<msg::SensorSample>();
  const std::string cs_type = wire::type_name<msg::ControllerState>();
  const std::string ev_type = wire::type_name<msg::SafetyEvent>();
  bool first = true;
  auto push = [&](Series& x, int64_t t, double v) {
    if (x.t.size() >= max_samples) {
      ++tr->skipped_;
      return;
    }
    // Recorded in arrival order: keep each series ascending for the window search.
    if (!x.t.empty() && t < x.t.back()) t = x.t.back();
    x.t.push_back(t);
    x.v.push_back(v);
  };
  while (cursor.next(m)) {
    if (!m.schema) continue;
    const int64_t t = static_cast<int64_t>(m.header.log_time);
    try {
      if (m.schema->name == ss_type) {
        wire::deserialize(m.data, m.size, s);
        auto& d = tr->dev_[s.device_id() == msg::DEVICE_RIGHT ? 1 : 0];
        d.seen = true;
        push(d.s[S_MOTOR_CURRENT], t, s.motor_current_a());
        push(d.s[S_APPLIED_CURRENT], t, s.applied_current_a());
        push(d.s[S_SPRING_DEFLECTION], t, s.spring_deflection_m());
        push(d.s[S_CABLE_TENSION], t, s.cable_tension_n());
        push(d.s[S_ANKLE_ANGLE], t, s.ankle_angle_rad());
        if (d.sample_seq.size() < max_samples) d.sample_seq.push_back(s.sequence_number());
      } else if (m.schema->name == cs_type) {
        wire::deserialize(m.data, m.size, st);
        auto& d = tr->dev_[st.device_id() == msg::DEVICE_RIGHT ? 1 : 0];
        d.seen = true;
        if (d.s[S_REFERENCE].t.size() < max_samples)
          d.state_of_sample[st.sample_sequence_number()] = d.s[S_REFERENCE].t.size();
        push(d.s[S_REFERENCE], t, st.reference());
        push(d.s[S_MEASURED], t, st.measured());
        push(d.s[S_ERROR], t, st.error());
        push(d.s[S_GAIT_PHASE], t, st.gait_phase());
        push(d.s[S_SUBLAW], t, static_cast<double>(st.active_sublaw()));
        push(d.s[S_CURRENT_COMMAND], t, st.current_command_a());
      } else if (m.schema->name == ev_type) {
        wire::deserialize(m.data, m.size, ev);
        json j{{"time_ns", ev.time_ns()},
               {"from", safety::state_name(ev.from_state())},
               {"to", safety::state_name(ev.to_state())},
               {"operator", ev.operator_id()},
               {"reason", ev.reason()}};
        if (ev.cause().reason() != msg::TRIP_NONE) {
          j["cause"] = {{"reason", safety::reason_name(ev.cause().reason())},
                        {"value", num(ev.cause().value())},
                        {"limit", num(ev.cause().limit())},
                        {"detail", ev.cause().detail()}};
        }
        if (tr->events_.size() < 1000) tr->events_.push_back(j.dump(-1, ' ', false, json::error_handler_t::replace));
      } else {
        continue;
      }
    } catch (const wire::DecodeError&) {
      ++tr->skipped_;
      continue;
    }
    if (first) tr->t0_ = t, first = false;
    tr->t0_ = std::min(tr->t0_, t);
    tr->t1_ = std::max(tr->t1_, t);
  }
  if (first)
    throw std::runtime_error(path + ": no sensor samples, controller states or safety events in this recording");
  return tr;
}

std::string Trial::info_json() const {
  json devices = json::array();
  for (int k = 0; k < 2; ++k) {
    if (dev_[k].seen) devices.push_back(k == 0 ? "left" : "right");
  }
  json events = json::array();
  for (const auto& e : events_) events.push_back(json::parse(e, nullptr, false));
  return json{{"t", "trial"},
              {"name", name_},
              {"t0", static_cast<double>(t0_) * 1e-9},
              {"t1", static_cast<double>(t1_) * 1e-9},
              {"metadata", metadata_},
              {"events", std::move(events)},
              {"devices", std::move(devices)},
              {"skipped", skipped_},
              {"truncated", truncation_}}
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string Trial::view_json(int64_t t0, int64_t t1, std::size_t columns) const {
  t0 = std::max(t0, t0_);
  t1 = std::min(t1, t1_ + 1);
  columns = std::clamp<std::size_t>(columns, 1, 4000);
  json plots = json::object();
  for (int k = 0; k < 2; ++k) {
    if (!dev_[k].seen) continue;
    json series = json::object();
    for (std::size_t i = 0; i < S_COUNT; ++i) {
      const auto cols = decimate(dev_[k].s[i].t, dev_[k].s[i].v, t0, t1, columns);
      if (cols.empty()) continue;
      json a = json::array();
      for (const auto& c : cols) {
        a.push_back(c.count ? json::array({static_cast<double>(c.t_ns) * 1e-9, c.min, c.max})
                            : json::array({static_cast<double>(c.t_ns) * 1e-9, nullptr, nullptr}));
      }
      series[series_name(i)] = std::move(a);
    }
    plots[k == 0 ? "left" : "right"] = std::move(series);
  }
  return json{{"t", "review"},
              {"t0", static_cast<double>(t0) * 1e-9},
              {"t1", static_cast<double>(t1) * 1e-9},
              {"columns", columns},
              {"plots", std::move(plots)}}
      .dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string Trial::csv(int64_t t0, int64_t t1, std::size_t max_rows) const {
  std::string out = "time_s,device";
  for (std::size_t i = 0; i < S_COUNT; ++i) out += std::string(",") + series_name(i);
  out += "\n";
  std::size_t rows = 0;
  char buf[64];
  for (int k = 0; k < 2; ++k) {
    const auto& d = dev_[k];
    const auto& ts = d.s[S_MOTOR_CURRENT].t;
    auto it = std::lower_bound(ts.begin(), ts.end(), t0);
    for (std::size_t r = static_cast<std::size_t>(it - ts.begin()); r < ts.size() && ts[r] < t1; ++r) {
      if (rows++ >= max_rows) {
        out += "# cut at " + std::to_string(max_rows) + " rows: select a shorter time span\n";
        return out;
      }
      std::snprintf(buf, sizeof buf, "%.6f", static_cast<double>(ts[r]) * 1e-9);
      out += buf;
      out += k == 0 ? ",left" : ",right";
      std::size_t si = SIZE_MAX;
      if (r < d.sample_seq.size()) {
        auto f = d.state_of_sample.find(d.sample_seq[r]);
        if (f != d.state_of_sample.end()) si = f->second;
      }
      for (std::size_t i = 0; i < S_COUNT; ++i) {
        out += ",";
        const bool from_state = i < S_MOTOR_CURRENT;
        const std::size_t idx = from_state ? si : r;
        if (idx < d.s[i].v.size() && std::isfinite(d.s[i].v[idx])) {
          std::snprintf(buf, sizeof buf, "%.9g", d.s[i].v[idx]);
          out += buf;
        }
      }
      out += "\n";
    }
  }
  return out;
}

}  // namespace talus::dashboard
