#include "talus/bridge/replay_backend.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "talus/config.hpp"
#include "talus/trialfile/recording_source.hpp"

namespace talus::bridge {
namespace replay {

std::unique_ptr<trialfile::RecordingSource> open(const std::string& file, const std::string& topic) {
  try {
    // hw_time_ns is needed to check the rate (an MCAP schema always has it).
    return trialfile::open_recording(file, {topic, msg::SensorSample::kTypeName, {"hw_time_ns"}});
  } catch (const trialfile::RecordingError& e) {
    throw config::ConfigError(e.what());
  }
}

std::vector<msg::SensorSample> read_samples(trialfile::RecordingSource& source) {
  try {
    auto samples = trialfile::read_all<msg::SensorSample>(source);
    for (const auto& w : source.warnings()) spdlog::warn("replay: {}", w);
    return samples;
  } catch (const trialfile::RecordingError& e) {
    throw config::ConfigError(e.what());
  }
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
const char* kind_name(msg::DeviceKind k) { return k == msg::DEVICE_KIND_CABLE ? "cable" : "series_elastic"; }
}  // namespace

ReplayBackend::ReplayBackend(const ReplayOptions& o) : ReplayBackend(o, *replay::open(o.file, o.topic)) {}

ReplayBackend::ReplayBackend(const ReplayOptions& o, trialfile::RecordingSource& source) : o_(o) {
  samples_ = replay::read_samples(source);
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
    throw config::ConfigError(
        fmt::format("{}: recorded at {:.1f} Hz (median hw_time_ns step {} ns), but the bridge "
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
  spdlog::info("replay summary: samples={} passes={} commands={} enabled={} max_abs_current_a={}", replayed_, passes(),
               commands_, enabled_, max_abs_a_);
}

}  // namespace talus::bridge
