#pragma once
// config/record.yaml: what talus-record writes and how (validated like every Talus config:
// unknown keys, wrong types and out-of-range values stop the program with file:line).
#include <cstdint>
#include <map>
#include <string>

#include "talus/mcap/writer.hpp"

namespace talus::record {

struct TrialInfo {
  std::string name;  // file stem; default <subject>_<UTC time>
  std::string subject_id;
  double subject_weight_kg = 0.0;  // 0 = not given
  std::string operator_id;
  std::string law;  // law under test as the lab names it (the controller's own is recorded too)
  std::map<std::string, double> gains;
  std::string notes;
};

struct RecordConfig {
  std::string file;                   // where this was loaded from
  std::string output_dir = "trials";  // relative: from the working directory
  TrialInfo trial;
  mcap::WriterOptions mcap;                  // compression, level, chunk size, background I/O
  int64_t chunk_max_age_ns = 1'000'000'000;  // a chunk reaches the file at least this often
  bool black_box = false;                    // keep only the seconds around trips / e-stops
  double black_box_pre_s = 10.0;
  double black_box_post_s = 5.0;
  std::size_t black_box_max_bytes = 512u << 20;
  double heartbeat_hz = 10.0;
  double drop_report_s = 5.0;  // how often new drops are logged
};

RecordConfig load_record_config(const std::string& file);

}  // namespace talus::record
