#pragma once
// Launch manifests (config/launch/*.yaml): which Talus processes to start, with which args.
#include <optional>
#include <string>
#include <vector>

namespace talus::launch {

struct ProcessSpec {
  std::string name;
  std::string program;  // talus-<tool>, found next to talus-launch
  std::vector<std::string> args;
  bool optional = false;  // skipped with a note when not built
  bool record = false;    // a recorder: dropped by --no-record
};

struct Manifest {
  std::string file;
  std::string name;
  std::vector<ProcessSpec> processes;
  std::vector<std::string> require_heartbeats;  // bridge | controller | supervisor | recorder
  bool arm = false;
  std::optional<bool> security;  // DDS Security for this run; unset: security.enabled of talus.yaml
};

Manifest load_manifest(const std::string& file);

}  // namespace talus::launch
