// talus-record: records every Talus topic of a trial into one MCAP file (docs/recording.md).
//   talus-record --subject S07 --weight 72.5 --law pid --gain kp=1200
//   talus-record --black-box            keep the last seconds in memory, write them on a trip/e-stop
// Exit codes: 0 complete, 1 the recording failed (full disk, unwritable path: also announced
// on talus/heartbeat with healthy=false), 2 bad command line or configuration.
#include <csignal>
#include <filesystem>
#include <iostream>

#include <spdlog/spdlog.h>

#include "talus/clock.hpp"
#include "talus/config.hpp"
#include "talus/process.hpp"
#include "talus/record/recorder.hpp"

using namespace talus;

int main(int argc, char** argv) {
  // Beyond a file size limit write() must fail with EFBIG (reported), not kill the recorder.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"talus-record: records every Talus topic into one MCAP file per trial"};
  CommonOptions common;
  add_common_options(app, common);
  std::string config_file, output, output_dir, trial, subject, operator_id, law, notes, compression;
  std::vector<std::string> gains;
  double weight = -1, duration = 0;
  bool black_box = false, overwrite = false;
  app.add_option("--config", config_file, "recorder configuration (default: <config-dir>/record.yaml)");
  app.add_option("--output,-o", output, "the .mcap file to write (default: <output_dir>/<trial>.mcap)");
  app.add_option("--output-dir", output_dir, "folder for recordings (default: record.yaml's output_dir)");
  app.add_option("--trial", trial, "trial name, the file stem (default: <subject>_<UTC date-time>)");
  app.add_option("--subject", subject, "subject id");
  app.add_option("--weight", weight, "subject weight [kg]")->check(CLI::Range(0.0, 400.0));
  app.add_option("--operator", operator_id, "operator");
  app.add_option("--law", law, "law under test")
      ->check(CLI::IsMember({"none", "adaptive_backstepping", "pid", "switched_cable"}));
  app.add_option("--gain", gains, "a gain of the law under test, name=value (repeatable)");
  app.add_option("--notes", notes, "free text for the trial metadata");
  app.add_option("--compression", compression, "none | lz4 | zstd (default: record.yaml's)")
      ->check(CLI::IsMember({"none", "lz4", "zstd"}));
  app.add_flag("--black-box", black_box,
               "keep the last seconds in memory; write them and what follows on a trip/e-stop");
  app.add_flag("--overwrite", overwrite, "replace an existing file (never the default: recordings are research data)");
  app.add_option("--duration", duration, "stop after this many seconds (default: until SIGINT/SIGTERM)");
  return run_cli("talus-record", app, argc, argv, [&]() -> int {
    const SystemConfig sys = load_system(common, "talus-record");
    const std::string cfg_path = config_path(common, config_file, "record.yaml");
    record::RecorderOptions o;
    o.config = record::load_record_config(cfg_path);
    auto& t = o.config.trial;
    if (!trial.empty()) t.name = trial;
    if (!subject.empty()) t.subject_id = subject;
    if (weight >= 0) t.subject_weight_kg = weight;
    if (!operator_id.empty()) t.operator_id = operator_id;
    if (!law.empty()) t.law = law;
    if (!notes.empty()) t.notes = notes;
    for (const auto& g : gains) {
      const auto eq = g.find('=');
      char* end = nullptr;
      const double v = eq == std::string::npos ? 0 : std::strtod(g.c_str() + eq + 1, &end);
      if (eq == std::string::npos || eq == 0 || !end || *end) {
        throw config::ConfigError("--gain '" + g + "': expected name=number, e.g. --gain kp=1200");
      }
      t.gains[g.substr(0, eq)] = v;
    }
    if (!compression.empty()) o.config.mcap.compression = mcap::parse_compression(compression);
    if (black_box) o.config.black_box = true;
    if (t.name.find('/') != std::string::npos)
      throw config::ConfigError("--trial '" + t.name + "': a name, not a path");
    if (output.empty()) {
      const std::string dir = output_dir.empty() ? o.config.output_dir : output_dir;
      output = (std::filesystem::path(dir) / (record::default_trial_name(t, realtime_ns()) + ".mcap")).string();
    }
    o.output_path = output;
    o.overwrite = overwrite;
    o.config_dir = sys.config_dir;
    o.instance = std::filesystem::path(output).stem().string();
    o.duration_s = duration;
    record::Recorder recorder(sys, std::move(o));
    const int rc = recorder.run();
    // The file is closed and synced by now; a hanging DDS teardown must not keep the recorder.
    exit_if_teardown_hangs("talus-record", rc, std::chrono::seconds(10));
    return rc;
  });
}
