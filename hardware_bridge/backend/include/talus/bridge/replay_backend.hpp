#pragma once
// replay: feeds the SensorSamples of a recorded trial to the bridge, one per tick, for
// open-loop regression of controllers (docs/backends/replay.md). The samples keep every
// recorded field (measurement, raw counts, validity, e-stop input, hardware time, truth);
// the bridge stamps ids, sequence numbers, publish time and the applied-output fields as for
// any backend. write() only counts what the controller commanded: nothing is driven.
//
// The samples come from a trialfile::RecordingSource (talus_trialfile, no DDS): an MCAP recording
// of talus-record (the device's sensor_sample topic, decoded with the schema in the file) or a
// CSV table in talus-export's layout (columns named by the IDL member paths: "heel_position_m",
// "raw.motor_encoder_counts", "valid.spring", ...).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "talus/bridge/backend.hpp"
#include "talus/trialfile/recording_source.hpp"

namespace talus::bridge {

struct ReplayOptions {
  std::string file;               // .csv (or .mcap)
  bool loop = false;              // start over at the end instead of ending
  int64_t period_ns = 1'000'000;  // bridge tick; the recording's sample period must match it
  msg::DeviceKind device_kind = msg::DEVICE_KIND_SERIES_ELASTIC;  // talus.yaml's; the recording must be of this kind
  std::string topic;  // MCAP: the channel replayed (the bridge sets topics::sensor_sample(device))
};

class ReplayBackend : public Backend {
 public:
  // Loads the whole recording; throws config::ConfigError naming file and line on any problem
  // (unreadable, unknown column, bad value, wrong device kind, sample rate != bridge rate).
  explicit ReplayBackend(const ReplayOptions& o);
  // The same with the samples from `source` (o.file only names it in messages).
  ReplayBackend(const ReplayOptions& o, trialfile::RecordingSource& source);

  std::string name() const override { return "replay"; }
  msg::DeviceKind device_kind() const override { return o_.device_kind; }
  bool read(msg::SensorSample& out) override;  // false with error() "end of recording ..." when exhausted
  void write(const ActuatorFrame& f) override;
  void safe_stop() override;  // logs the summary; there is no actuator to stop
  std::string error() const override { return error_; }

  std::size_t size() const { return samples_.size(); }
  uint64_t samples_replayed() const { return replayed_; }
  uint64_t passes() const { return pass_ + 1; }
  uint64_t commands() const { return commands_; }
  uint64_t commands_enabled() const { return enabled_; }
  double max_abs_command_a() const { return max_abs_a_; }

 private:
  ReplayOptions o_;
  std::vector<msg::SensorSample> samples_;
  std::size_t next_ = 0;
  uint64_t pass_ = 0;
  int64_t span_ns_ = 0;         // last - first hw_time of the recording
  int64_t time_offset_ns_ = 0;  // added to hw_time on later passes so it stays monotonic
  uint64_t replayed_ = 0;
  uint64_t commands_ = 0;
  uint64_t enabled_ = 0;
  double max_abs_a_ = 0.0;
  std::string error_;
};

namespace replay {

// A recording's SensorSamples (.mcap: the channel `topic`; else CSV), opened as the backend does.
std::unique_ptr<trialfile::RecordingSource> open(const std::string& file, const std::string& topic);
// Every sample of `source`; throws config::ConfigError naming the file and line or message.
std::vector<msg::SensorSample> read_samples(trialfile::RecordingSource& source);

// Median hw_time step of a recording [ns] (0 with fewer than two samples).
int64_t median_period_ns(const std::vector<msg::SensorSample>& samples);

}  // namespace replay
}  // namespace talus::bridge
