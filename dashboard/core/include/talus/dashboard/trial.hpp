#pragma once
// Review mode: a recorded trial (MCAP from trials/, read with talus_trialfile) held in memory as the
// same series the live page plots, decimated min/max per column for any time window, and
// exported as CSV at full rate. No DDS.
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "talus/dashboard/live_model.hpp"

namespace talus::dashboard {

struct TrialFile {
  std::string path;  // relative to the trials folder, '/'-separated
  uint64_t bytes = 0;
  int64_t mtime_s = 0;
};

// Every *.mcap up to three folders below `root`, newest first (at most `max_files`).
std::vector<TrialFile> list_trials(const std::string& root, std::size_t max_files = 500);
// `relative` resolved inside `root`, or "" when it is not a listed kind of path (absolute, "..",
// not ending in .mcap, not a regular file, or outside `root` after resolving links).
std::string resolve_trial(const std::string& root, const std::string& relative);

class Trial {
 public:
  // Reads the whole file (a truncated recording too, up to its last complete chunk). At most
  // `max_samples` messages per series are kept (the rest is counted). Throws on a bad file.
  static std::unique_ptr<Trial> load(const std::string& path, const std::string& name, std::size_t max_samples);

  int64_t t0_ns() const { return t0_; }
  int64_t t1_ns() const { return t1_; }
  // {"t":"trial","name",...,"t0","t1","metadata":{...},"events":[...],"devices":[...]}
  std::string info_json() const;
  // {"t":"review","t0","t1","plots":{"left":{"reference":[[t_s,min,max]...]}}}
  std::string view_json(int64_t t0_ns, int64_t t1_ns, std::size_t columns) const;
  // time_s,device,<series...>: one row per SensorSample in [t0, t1) with the ControllerState
  // that answered it; at most `max_rows` rows (then the last line says it was cut).
  std::string csv(int64_t t0_ns, int64_t t1_ns, std::size_t max_rows) const;

 private:
  struct Series {
    std::vector<int64_t> t;
    std::vector<double> v;
  };
  struct Device {
    bool seen = false;
    Series s[S_COUNT];
    std::vector<uint64_t> sample_seq;                 // per SensorSample row
    std::map<uint64_t, std::size_t> state_of_sample;  // sample seq -> index in the state series
  };
  std::string name_;
  int64_t t0_ = 0, t1_ = 0;
  Device dev_[2];
  std::map<std::string, std::map<std::string, std::string>> metadata_;
  std::vector<std::string> events_;  // JSON
  uint64_t skipped_ = 0;
  std::string truncation_;
};

}  // namespace talus::dashboard
