#pragma once
// A process's end-of-run numbers as one JSON file (`--stats-json FILE` of talus-bridge and the
// bench programs), for ./talus bench. Written once, after the loop ended: never on a 1 kHz path.
#include <nlohmann/json.hpp>
#include <string>

#include "talus/histogram.hpp"

namespace talus {

// {count, mean_us, p50_us, p90_us, p99_us, p999_us, max_us} of a histogram of nanoseconds.
nlohmann::json histogram_json(const LatencyHistogram& h);

// Writes `j` to `path` atomically (a temporary file in the same folder, fsync, rename): a
// reader sees the whole file or none. Throws std::runtime_error naming the path.
void write_json_file(const std::string& path, const nlohmann::json& j);

}  // namespace talus
