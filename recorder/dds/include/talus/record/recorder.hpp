#pragma once
// talus-record's engine: subscribes to every Talus topic of both devices with the
// "<class>.record" reader profiles and raw type supports, and writes what arrives, exactly as
// it was on the wire, to one MCAP file per trial.
//
// Nothing is lost silently: RTPS sequence gaps per writer, the contracts' own sequence
// numbers (SensorSample.sequence_number, ..., Heartbeat.counter) and DDS sample-lost
// notifications are counted per topic, logged while recording and written into the file
// ("trial_end" metadata). A write failure (full disk, unwritable path) is logged with the
// path and reason and announced on talus/heartbeat (ROLE_RECORDER, healthy=false).
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "talus/record/trial_config.hpp"
#include "talus/system_config.hpp"

namespace talus::record {

struct RecorderOptions {
  RecordConfig config;
  std::string output_path;  // the .mcap file to create
  bool overwrite = false;
  std::string config_dir;  // every *.yaml / *.xml below it goes into the "config" metadata
  std::string instance = "main";
  double duration_s = 0.0;  // 0: until SIGINT/SIGTERM
};

struct TopicCounters {
  uint64_t received = 0;
  uint64_t written = 0;
  uint64_t sequence_gaps = 0;      // missing contract sequence numbers (the headline "dropped")
  uint64_t rtps_gaps = 0;          // missing RTPS sequence numbers per writer
  uint64_t dds_lost = 0;           // DDS SAMPLE_LOST status (includes what was lost before the recorder joined)
  uint64_t sequence_restarts = 0;  // one writer's numbers went backwards (a restarted process is a new writer)
  uint64_t unwritten = 0;          // received after a write failure, or beyond the black-box window
  uint64_t decode_errors = 0;
};

class Recorder {
 public:
  Recorder(const SystemConfig& sys, RecorderOptions opts);
  ~Recorder();
  // Records until shutdown is requested or the duration passes. Returns the exit code:
  // 0 complete, 1 the recording failed or is incomplete (reason logged).
  int run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// "<subject>_<YYYYmmdd-HHMMSS>" (UTC) or the configured name, made file-name safe.
std::string default_trial_name(const TrialInfo& t, int64_t realtime_ns);
std::string iso8601_utc(int64_t realtime_ns);

}  // namespace talus::record
