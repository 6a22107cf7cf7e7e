#include "talus/record/trial_config.hpp"

#include "talus/config.hpp"

namespace talus::record {

RecordConfig load_record_config(const std::string& file) {
  using config::ConfigNode;
  using config::Range;
  const ConfigNode root = ConfigNode::load_file(file);
  RecordConfig c;
  c.file = file;
  c.output_dir = root.optional<std::string>("output_dir", c.output_dir);
  if (c.output_dir.empty()) root.fail("output_dir", "must not be empty");

  if (auto t = root.optional_child("trial")) {
    c.trial.name = t->optional<std::string>("name", "");
    c.trial.subject_id = t->optional<std::string>("subject_id", "");
    c.trial.subject_weight_kg = t->optional<double>("subject_weight_kg", 0.0, Range<double>{0.0, 400.0});
    c.trial.operator_id = t->optional<std::string>("operator", "");
    c.trial.law = t->optional_choice("law", "", {"", "none", "adaptive_backstepping", "pid", "switched_cable"});
    c.trial.notes = t->optional<std::string>("notes", "");
    if (auto g = t->optional_child("gains")) {
      if (g->yaml().IsMap()) {
        for (const auto& kv : g->yaml()) {
          const std::string k = kv.first.as<std::string>();
          c.trial.gains[k] = g->required<double>(k);
        }
      }
    }
    if (c.trial.name.find('/') != std::string::npos) t->fail("name", "must be a file name, not a path");
  }

  if (auto m = root.optional_child("mcap")) {
    const std::string comp = m->optional_choice("compression", "zstd", {"none", "lz4", "zstd"});
    c.mcap.compression = mcap::parse_compression(comp);
    const int lo = c.mcap.compression == mcap::Compression::Lz4 ? 0 : 1;
    const int hi = c.mcap.compression == mcap::Compression::Lz4 ? 12 : 19;
    c.mcap.compression_level =
        m->optional<int>("compression_level", c.mcap.compression == mcap::Compression::Lz4 ? 0 : 3, Range<int>{lo, hi});
    c.mcap.chunk_size = static_cast<std::size_t>(m->optional<int>("chunk_size_kib", 1024, Range<int>{4, 65536})) * 1024;
    c.chunk_max_age_ns =
        static_cast<int64_t>(m->optional<double>("chunk_max_age_s", 1.0, Range<double>{0.01, 1.0}) * 1e9);
    c.mcap.sync_each_chunk = m->optional<bool>("fsync", true);
    c.mcap.max_pending_bytes = static_cast<std::size_t>(m->optional<int>("max_pending_mib", 64, Range<int>{1, 4096}))
                               << 20;
  }
  c.mcap.background = true;

  if (auto b = root.optional_child("black_box")) {
    c.black_box = b->optional<bool>("enabled", false);
    c.black_box_pre_s = b->optional<double>("pre_s", 10.0, Range<double>{0.1, 600.0});
    c.black_box_post_s = b->optional<double>("post_s", 5.0, Range<double>{0.0, 600.0});
    c.black_box_max_bytes = static_cast<std::size_t>(b->optional<int>("max_memory_mib", 512, Range<int>{1, 16384}))
                            << 20;
  }
  c.heartbeat_hz = root.optional<double>("heartbeat_hz", 10.0, Range<double>{1.0, 100.0});
  c.drop_report_s = root.optional<double>("drop_report_s", 5.0, Range<double>{0.5, 3600.0});
  root.finish();
  return c;
}

}  // namespace talus::record
