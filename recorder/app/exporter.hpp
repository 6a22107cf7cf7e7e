#pragma once
// talus-export's work: one CSV per topic (dotted column names, units in columns.csv), the
// metadata as JSON and a MATLAB loader (load_trial.m), decoded with the schema in the file.
#include <cstdint>
#include <set>
#include <string>

namespace talus::exporter {

struct ExportOptions {
  std::string input;
  std::string out_dir;
  std::set<std::string> topics;  // empty: all
  bool enums_as_numbers = false;
  bool allow_truncated = false;
};

struct ExportReport {
  uint64_t messages = 0;
  uint64_t files = 0;
};

ExportReport export_trial(const ExportOptions& o);

// "talus/left/sensor_sample" -> "talus__left__sensor_sample"
std::string file_stem_of(const std::string& topic);

}  // namespace talus::exporter
