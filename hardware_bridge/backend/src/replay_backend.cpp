#include "talus/bridge/replay_backend.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <stdexcept>
#include <type_traits>

#include "talus/config.hpp"
#include "talus/mcap/reader.hpp"
#include "talus/topics.hpp"
#include "talus/wire.hpp"

namespace talus::bridge {
namespace replay {
namespace {

// Enumerator names in IDL order (talus-export writes names unless --enums-as-numbers).
const std::vector<const char*>& enum_names(msg::DeviceId) {
  static const std::vector<const char*> n{"DEVICE_LEFT", "DEVICE_RIGHT"};
  return n;
}
const std::vector<const char*>& enum_names(msg::DeviceKind) {
  static const std::vector<const char*> n{"DEVICE_KIND_SERIES_ELASTIC", "DEVICE_KIND_CABLE"};
  return n;
}
const std::vector<const char*>& enum_names(msg::OutputGate) {
  static const std::vector<const char*> n{"GATE_OPEN",          "GATE_NO_COMMAND",       "GATE_COMMAND_STALE",
                                          "GATE_NOT_ARMED",     "GATE_SUPERVISOR_STALE", "GATE_HARDWARE_ESTOP",
                                          "GATE_COMMAND_REJECTED", "GATE_CONTROLLER_ZERO",
                                          "GATE_SUPERVISOR_CONFLICT", "GATE_COMMAND_CONFLICT"};
  return n;
}

template <typename T>
void parse_int(const std::string& t, T& v, const char* type) {
  T x{};
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
  if (ec != std::errc() || end != t.data() + t.size()) throw std::invalid_argument("'" + t + "' is not a " + type);
  v = x;
}

template <typename T>
void parse_into(const std::string& t, T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    if (t == "1" || t == "true") v = true;
    else if (t == "0" || t == "false") v = false;
    else throw std::invalid_argument("'" + t + "' is not a boolean (0, 1, true, false)");
  } else if constexpr (std::is_enum_v<T>) {
    const auto& names = enum_names(v);
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (t == names[i]) {
        v = static_cast<T>(i);
        return;
      }
    }
    uint32_t u = 0;
    try {
      parse_int(t, u, "enum value");
    } catch (const std::invalid_argument&) {
      throw std::invalid_argument("'" + t + "' is neither an enumerator name (" + names.front() + ", ...) nor its number");
    }
    if (u >= names.size()) {
      throw std::invalid_argument("'" + t + "' is out of range for this enum (0.." + std::to_string(names.size() - 1) + ")");
    }
    v = static_cast<T>(u);
  } else if constexpr (std::is_floating_point_v<T>) {
    if (t.empty()) throw std::invalid_argument("empty value");
    errno = 0;
    char* end = nullptr;
    const double x = std::strtod(t.c_str(), &end);
    if (end != t.c_str() + t.size()) throw std::invalid_argument("'" + t + "' is not a number");
    if (errno == ERANGE && std::isinf(x)) throw std::invalid_argument("'" + t + "' overflows a double");
    v = x;
  } else {
    parse_int(t, v, std::is_signed_v<T> ? "signed integer in range" : "unsigned integer in range");
  }
}

template <typename T>
void append_value(std::string& o, T v) {
  if constexpr (std::is_same_v<T, bool>) {
    o += v ? '1' : '0';
  } else if constexpr (std::is_enum_v<T>) {
    o += std::to_string(static_cast<uint32_t>(v));
  } else if constexpr (std::is_floating_point_v<T>) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.17g", v);  // round-trips every double exactly
    o += buf;
  } else {
    o += std::to_string(v);
  }
}

#define TALUS_CSV_COLUMN(path, expr)                                                     \
  Column {                                                                               \
    path, [](msg::SensorSample& s, const std::string& t) { parse_into(t, s.expr); },     \
        [](const msg::SensorSample& s, std::string& o) { append_value(o, s.expr); }      \
  }

std::vector<Column> make_columns() {
  return {
      TALUS_CSV_COLUMN("device_id", device_id()),
      TALUS_CSV_COLUMN("device_kind", device_kind()),
      TALUS_CSV_COLUMN("sequence_number", sequence_number()),
      TALUS_CSV_COLUMN("hw_time_ns", hw_time_ns()),
      TALUS_CSV_COLUMN("publish_time_ns", publish_time_ns()),
      TALUS_CSV_COLUMN("transmission_position_m", transmission_position_m()),
      TALUS_CSV_COLUMN("transmission_velocity_mps", transmission_velocity_mps()),
      TALUS_CSV_COLUMN("heel_position_m", heel_position_m()),
      TALUS_CSV_COLUMN("heel_velocity_mps", heel_velocity_mps()),
      TALUS_CSV_COLUMN("spring_deflection_m", spring_deflection_m()),
      TALUS_CSV_COLUMN("motor_current_a", motor_current_a()),
      TALUS_CSV_COLUMN("arch_fsr_v", arch_fsr_v()),
      TALUS_CSV_COLUMN("ankle_angle_rad", ankle_angle_rad()),
      TALUS_CSV_COLUMN("ankle_velocity_radps", ankle_velocity_radps()),
      TALUS_CSV_COLUMN("motor_angle_rad", motor_angle_rad()),
      TALUS_CSV_COLUMN("motor_velocity_radps", motor_velocity_radps()),
      TALUS_CSV_COLUMN("cable_tension_n", cable_tension_n()),
      TALUS_CSV_COLUMN("heel_fsr_v", heel_fsr_v()),
      TALUS_CSV_COLUMN("toe_fsr_v", toe_fsr_v()),
      TALUS_CSV_COLUMN("raw.motor_encoder_counts", raw().motor_encoder_counts()),
      TALUS_CSV_COLUMN("raw.spring_pot_adc", raw().spring_pot_adc()),
      TALUS_CSV_COLUMN("raw.arch_fsr_adc", raw().arch_fsr_adc()),
      TALUS_CSV_COLUMN("raw.motor_current_adc", raw().motor_current_adc()),
      TALUS_CSV_COLUMN("raw.ankle_encoder_counts", raw().ankle_encoder_counts()),
      TALUS_CSV_COLUMN("raw.load_cell_adc", raw().load_cell_adc()),
      TALUS_CSV_COLUMN("raw.heel_fsr_adc", raw().heel_fsr_adc()),
      TALUS_CSV_COLUMN("raw.toe_fsr_adc", raw().toe_fsr_adc()),
      TALUS_CSV_COLUMN("hw_estop_active", hw_estop_active()),
      TALUS_CSV_COLUMN("applied_current_a", applied_current_a()),
      TALUS_CSV_COLUMN("applied_command_sequence_number", applied_command_sequence_number()),
      TALUS_CSV_COLUMN("output_gate", output_gate()),
      TALUS_CSV_COLUMN("applied_current_clamped", applied_current_clamped()),
      TALUS_CSV_COLUMN("counters.commands_applied", counters().commands_applied()),
      TALUS_CSV_COLUMN("counters.commands_rejected", counters().commands_rejected()),
      TALUS_CSV_COLUMN("counters.commands_clamped", counters().commands_clamped()),
      TALUS_CSV_COLUMN("counters.commands_late", counters().commands_late()),
      TALUS_CSV_COLUMN("counters.watchdog_zeroed_ticks", counters().watchdog_zeroed_ticks()),
      TALUS_CSV_COLUMN("counters.frames_corrupt", counters().frames_corrupt()),
      TALUS_CSV_COLUMN("counters.frames_late", counters().frames_late()),
      TALUS_CSV_COLUMN("counters.frames_duplicate", counters().frames_duplicate()),
      TALUS_CSV_COLUMN("counters.frames_missing", counters().frames_missing()),
      TALUS_CSV_COLUMN("counters.overruns", counters().overruns()),
      TALUS_CSV_COLUMN("counters.status_foreign", counters().status_foreign()),
      TALUS_CSV_COLUMN("counters.commands_foreign", counters().commands_foreign()),
      TALUS_CSV_COLUMN("counters.conflict_zeroed_ticks", counters().conflict_zeroed_ticks()),
      TALUS_CSV_COLUMN("valid.transmission", valid().transmission()),
      TALUS_CSV_COLUMN("valid.spring", valid().spring()),
      TALUS_CSV_COLUMN("valid.motor_current", valid().motor_current()),
      TALUS_CSV_COLUMN("valid.arch_fsr", valid().arch_fsr()),
      TALUS_CSV_COLUMN("valid.ankle", valid().ankle()),
      TALUS_CSV_COLUMN("valid.motor_angle", valid().motor_angle()),
      TALUS_CSV_COLUMN("valid.cable_tension", valid().cable_tension()),
      TALUS_CSV_COLUMN("valid.heel_fsr", valid().heel_fsr()),
      TALUS_CSV_COLUMN("valid.toe_fsr", valid().toe_fsr()),
      TALUS_CSV_COLUMN("truth.present", truth().present()),
      TALUS_CSV_COLUMN("truth.heel_position_m", truth().heel_position_m()),
      TALUS_CSV_COLUMN("truth.heel_velocity_mps", truth().heel_velocity_mps()),
      TALUS_CSV_COLUMN("truth.transmission_position_m", truth().transmission_position_m()),
      TALUS_CSV_COLUMN("truth.ankle_angle_rad", truth().ankle_angle_rad()),
      TALUS_CSV_COLUMN("truth.cable_tension_n", truth().cable_tension_n()),
      TALUS_CSV_COLUMN("truth.disturbance_n", truth().disturbance_n()),
      TALUS_CSV_COLUMN("truth.gait_phase", truth().gait_phase()),
      TALUS_CSV_COLUMN("truth.stride_period_s", truth().stride_period_s()),
  };
}
#undef TALUS_CSV_COLUMN

// Without surrounding blanks and quotes (no SensorSample value contains a comma or a quote).
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  std::string t = s.substr(b, e - b + 1);
  if (t.size() >= 2 && t.front() == '"' && t.back() == '"') t = t.substr(1, t.size() - 2);
  return t;
}

void split(const std::string& line, std::vector<std::string>& cells) {
  cells.clear();
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    cells.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
}

[[noreturn]] void fail(const std::string& file, std::size_t line, const std::string& what) {
  throw config::ConfigError(file + ":" + std::to_string(line) + ": " + what);
}

}  // namespace

const std::vector<Column>& sample_columns() {
  static const std::vector<Column> columns = make_columns();
  return columns;
}

void write_csv_header(std::ostream& out) {
  std::string line;
  for (const auto& c : sample_columns()) {
    if (!line.empty()) line += ',';
    line += c.name;
  }
  out << line << '\n';
}

void write_csv_row(std::ostream& out, const msg::SensorSample& s) {
  std::string line;
  bool first = true;
  for (const auto& c : sample_columns()) {
    if (!first) line += ',';
    first = false;
    c.format(s, line);
  }
  out << line << '\n';
}

std::vector<msg::SensorSample> read_csv(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw config::ConfigError(file + ": cannot open recording");
  std::map<std::string, const Column*> by_name;
  for (const auto& c : sample_columns()) by_name[c.name] = &c;

  std::vector<const Column*> header;
  std::vector<std::string> cells;
  std::vector<msg::SensorSample> samples;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;  // blank lines and comments (e.g. trial metadata)
    split(t, cells);
    if (header.empty()) {
      std::map<std::string, std::size_t> seen;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i].rfind("mcap.", 0) == 0) {  // talus-export's log/publish time and sequence: not sample fields
          header.push_back(nullptr);
          continue;
        }
        const auto it = by_name.find(cells[i]);
        if (it == by_name.end()) {
          fail(file, line_no, "column " + std::to_string(i + 1) + " '" + cells[i] +
                                  "' is not a SensorSample field (names are IDL paths such as heel_position_m, "
                                  "raw.spring_pot_adc, valid.spring; docs/backends/replay.md)");
        }
        if (!seen.emplace(cells[i], i).second) {
          fail(file, line_no, "column '" + cells[i] + "' appears twice (columns " + std::to_string(seen[cells[i]] + 1) +
                                  " and " + std::to_string(i + 1) + ")");
        }
        header.push_back(it->second);
      }
      if (!seen.count("hw_time_ns")) fail(file, line_no, "header has no hw_time_ns column (needed to check the rate)");
      continue;
    }
    if (cells.size() != header.size()) {
      fail(file, line_no, std::to_string(cells.size()) + " values, but the header has " +
                              std::to_string(header.size()) + " columns");
    }
    msg::SensorSample s;  // columns not in the file stay 0 / false (validity false = not measured)
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (!header[i]) continue;
      try {
        header[i]->parse(s, cells[i]);
      } catch (const std::invalid_argument& e) {
        fail(file, line_no, "column " + std::to_string(i + 1) + " (" + header[i]->name + "): " + e.what());
      }
    }
    samples.push_back(s);
  }
  if (header.empty()) throw config::ConfigError(file + ": no header row (an empty file?)");
  return samples;
}

bool mcap_supported() { return true; }

std::vector<msg::SensorSample> read_mcap(const std::string& file, msg::DeviceId device) {
  const std::string topic = topics::sensor_sample(device).name;
  std::vector<msg::SensorSample> samples;
  try {
    mcap::ReadOptions ro;
    ro.allow_truncated = true;  // a recorder that was killed still left every complete chunk
    mcap::McapReader reader(file, ro);
    if (reader.truncated()) {
      spdlog::warn("replay: {} is incomplete ({}); replaying its complete chunks", file, reader.truncation());
    }
    if (!reader.channel_by_topic(topic)) {
      std::string have;
      for (const auto& [id, ch] : reader.channels()) have += (have.empty() ? "" : ", ") + ch.topic;
      throw config::ConfigError(file + ": no channel " + topic + " (the recording has: " +
                                (have.empty() ? "no channels" : have) + ")");
    }
    auto cursor = reader.messages({topic});
    mcap::MessageView m;
    msg::SensorSample s;
    while (cursor.next(m)) {
      try {
        wire::decode(m, s);
      } catch (const wire::DecodeError& e) {
        throw config::ConfigError(file + ": message " + std::to_string(samples.size() + 1) + " on " + topic +
                                  " (log time " + std::to_string(m.header.log_time) + "): " + e.what());
      }
      samples.push_back(s);
    }
    for (const auto& p : cursor.report().problems) spdlog::warn("replay: {}: {}", file, p);
  } catch (const config::ConfigError&) {
    throw;
  } catch (const std::exception& e) {  // FormatError (with the file offset), IoError
    throw config::ConfigError(file + ": " + e.what());
  }
  return samples;
}

int64_t median_period_ns(const std::vector<msg::SensorSample>& samples) {
  if (samples.size() < 2) return 0;
  std::vector<int64_t> d;
  d.reserve(samples.size() - 1);
  for (std::size_t i = 1; i < samples.size(); ++i) d.push_back(samples[i].hw_time_ns() - samples[i - 1].hw_time_ns());
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

}  // namespace replay

namespace {
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
const char* kind_name(msg::DeviceKind k) { return k == msg::DEVICE_KIND_CABLE ? "cable" : "series_elastic"; }
}  // namespace

ReplayBackend::ReplayBackend(const ReplayOptions& o) : o_(o) {
  samples_ = ends_with(o_.file, ".mcap") ? replay::read_mcap(o_.file, o_.device_id) : replay::read_csv(o_.file);
  if (samples_.empty()) throw config::ConfigError(o_.file + ": the recording holds no samples");
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    if (samples_[i].device_kind() != o_.device_kind) {
      throw config::ConfigError(o_.file + ": sample " + std::to_string(i + 1) + " is from a " +
                                kind_name(samples_[i].device_kind()) + " device, but this device is " +
                                kind_name(o_.device_kind) + " in talus.yaml");
    }
  }
  // Replaying at another rate than recorded would feed a controller wrong dynamics.
  const int64_t median = replay::median_period_ns(samples_);
  if (median > 0 && std::llabs(median - o_.period_ns) * 100 > o_.period_ns) {
    throw config::ConfigError(fmt::format("{}: recorded at {:.1f} Hz (median hw_time_ns step {} ns), but the bridge "
                                          "ticks at {:.1f} Hz: set rate_hz to the recorded rate",
                                          o_.file, 1e9 / median, median, 1e9 / o_.period_ns));
  }
  std::size_t irregular = 0;
  for (std::size_t i = 1; i < samples_.size(); ++i) {
    const int64_t d = samples_[i].hw_time_ns() - samples_[i - 1].hw_time_ns();
    if (std::llabs(d - o_.period_ns) * 10 > o_.period_ns) ++irregular;
  }
  span_ns_ = samples_.back().hw_time_ns() - samples_.front().hw_time_ns();
  spdlog::info("replay: {} samples ({:.3f} s) from {}, {}{}", samples_.size(), span_ns_ / 1e9, o_.file,
               o_.loop ? "looping" : "once",
               irregular ? fmt::format(", {} steps off the period by more than 10%", irregular) : std::string());
}

bool ReplayBackend::read(msg::SensorSample& out) {
  if (next_ == samples_.size()) {
    if (!o_.loop) {
      error_ = "end of recording " + o_.file + " (" + std::to_string(samples_.size()) + " samples)";
      return false;
    }
    next_ = 0;
    ++pass_;
    time_offset_ns_ += span_ns_ + o_.period_ns;  // hw_time keeps increasing across passes
  }
  out = samples_[next_++];
  out.hw_time_ns(out.hw_time_ns() + time_offset_ns_);
  ++replayed_;
  return true;
}

void ReplayBackend::write(const ActuatorFrame& f) {
  ++commands_;
  if (f.enable) ++enabled_;
  if (std::isfinite(f.current_a)) max_abs_a_ = std::max(max_abs_a_, std::abs(f.current_a));
}

void ReplayBackend::safe_stop() {
  spdlog::info("replay summary: samples={} passes={} commands={} enabled={} max_abs_current_a={}", replayed_,
               passes(), commands_, enabled_, max_abs_a_);
}

}  // namespace talus::bridge
