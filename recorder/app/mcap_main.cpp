// talus-mcap: look into and repair MCAP recordings.
//   talus-mcap info FILE              header, channels, schemas, statistics, metadata names
//   talus-mcap check FILE             full structural check (CRCs, index, statistics); exit 1 if not valid
//   talus-mcap recover IN OUT         complete, indexed copy of a truncated/damaged file (recorder killed)
//   talus-mcap cat FILE [--topic T]   messages decoded with the schema embedded in the file, as JSON lines
//   talus-mcap metadata FILE [NAME]   metadata records as JSON
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "talus/mcap/cdr.hpp"
#include "talus/mcap/idl.hpp"
#include "talus/mcap/reader.hpp"

using namespace talus::mcap;

namespace {

int info(const std::string& path, bool allow_truncated) {
  ReadOptions ro;
  ro.allow_truncated = allow_truncated;
  ro.skip_bad_chunks = allow_truncated;
  McapReader r(path, ro);
  std::cout << "file:      " << path << " (" << r.file_size() << " bytes)\n";
  std::cout << "profile:   '" << r.header().profile << "'\nlibrary:   " << r.header().library << "\n";
  if (r.truncated()) std::cout << "INCOMPLETE: " << r.truncation() << "\n";
  std::cout << "summary:   " << (r.has_summary() ? "yes" : "no") << ", " << r.chunk_indexes().size()
            << " chunk indexes\n";
  if (const auto& s = r.statistics()) {
    std::cout << "messages:  " << s->message_count << " in " << s->chunk_count << " chunks, "
              << (s->message_end_time - s->message_start_time) * 1e-9 << " s\n";
  }
  std::map<std::string, uint64_t> comp;
  for (const auto& ci : r.chunk_indexes()) comp[ci.compression.empty() ? "none" : ci.compression] += 1;
  for (const auto& [k, n] : comp) std::cout << "chunks:    " << n << " " << k << "\n";
  for (const auto& [id, c] : r.channels()) {
    const auto& sc = r.schemas();
    const auto it = sc.find(c.schema_id);
    uint64_t n = 0;
    if (r.statistics() && r.statistics()->channel_message_counts.count(id))
      n = r.statistics()->channel_message_counts.at(id);
    std::cout << "channel " << id << ": " << c.topic << "  [" << c.message_encoding << ", "
              << (it == sc.end() ? "no schema" : it->second.name + " (" + it->second.encoding + ")") << "]  " << n
              << " messages\n";
  }
  std::map<std::string, std::pair<int, std::size_t>> md;
  for (const auto& m : r.metadata()) {
    md[m.name].first += 1;
    md[m.name].second += m.metadata.size();
  }
  for (const auto& [n, c] : md) std::cout << "metadata:  " << n << " x" << c.first << " (" << c.second << " keys)\n";
  return 0;
}

int check(const std::string& path) {
  McapReader r(path);
  const auto problems = validate(r);
  for (const auto& p : problems) std::cout << "problem: " << p << "\n";
  if (problems.empty()) std::cout << path << ": valid MCAP (CRCs, index, statistics checked)\n";
  return problems.empty() ? 0 : 1;
}

int recover_cmd(const std::string& in, const std::string& out, const std::string& compression) {
  const auto rep = recover(in, out, compression);
  std::cout << (rep.source_was_complete ? "source was complete; " : "source was incomplete; ") << "recovered "
            << rep.messages << " messages from " << rep.chunks << " chunks into " << out << "\n";
  if (rep.chunks_skipped) std::cout << rep.chunks_skipped << " damaged chunks skipped\n";
  for (const auto& p : rep.problems) std::cout << "note: " << p << "\n";
  return 0;
}

int cat(const std::string& path, const std::vector<std::string>& topics, bool allow_truncated) {
  ReadOptions ro;
  ro.allow_truncated = allow_truncated;
  ro.skip_bad_chunks = allow_truncated;
  McapReader r(path, ro);
  std::map<uint16_t, std::pair<idl::Schema, const idl::Type*>> parsed;
  auto cursor = r.messages(std::set<std::string>(topics.begin(), topics.end()));
  MessageView m;
  while (cursor.next(m)) {
    nlohmann::json line = {{"topic", m.channel->topic},
                           {"sequence", m.header.sequence},
                           {"log_time", m.header.log_time},
                           {"publish_time", m.header.publish_time}};
    if (m.schema && m.schema->encoding == "omgidl" && m.channel->message_encoding == "cdr") {
      auto it = parsed.find(m.schema->id);
      if (it == parsed.end()) {
        idl::Schema s = idl::Schema::parse(m.schema->data, "schema " + m.schema->name);
        const idl::Type* root = &s.root(m.schema->name);
        it = parsed.emplace(m.schema->id, std::make_pair(std::move(s), root)).first;
      }
      line["message"] = cdr::decode(*it->second.second, m.data, m.size);
    } else {
      line["bytes"] = m.size;
    }
    std::cout << line.dump() << "\n";
  }
  return 0;
}

int metadata(const std::string& path, const std::string& name) {
  McapReader r(path);
  nlohmann::json out = nlohmann::json::array();
  for (const auto& m : r.metadata()) {
    if (!name.empty() && m.name != name) continue;
    out.push_back({{"name", m.name}, {"metadata", m.metadata}});
  }
  std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"talus-mcap: inspect, check and recover MCAP recordings"};
  app.require_subcommand(1);
  std::string file, out, name, compression = "zstd";
  std::vector<std::string> topics;
  bool allow_truncated = false;
  auto* i = app.add_subcommand("info", "header, channels, statistics, metadata");
  i->add_option("file", file)->required();
  i->add_flag("--allow-truncated", allow_truncated, "read what is complete in an unfinished file");
  auto* c = app.add_subcommand("check", "full structural check: CRCs, index, statistics");
  c->add_option("file", file)->required();
  auto* rc = app.add_subcommand("recover", "complete, indexed copy of a truncated or damaged file");
  rc->add_option("in", file)->required();
  rc->add_option("out", out)->required();
  rc->add_option("--compression", compression)->check(CLI::IsMember({"none", "lz4", "zstd"}));
  auto* ct = app.add_subcommand("cat", "messages as JSON lines, decoded with the embedded schema");
  ct->add_option("file", file)->required();
  ct->add_option("--topic", topics, "only these topics");
  ct->add_flag("--allow-truncated", allow_truncated, "read what is complete in an unfinished file");
  auto* md = app.add_subcommand("metadata", "metadata records as JSON");
  md->add_option("file", file)->required();
  md->add_option("name", name, "only records with this name");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*i) return info(file, allow_truncated);
    if (*c) return check(file);
    if (*rc) return recover_cmd(file, out, compression);
    if (*ct) return cat(file, topics, allow_truncated);
    if (*md) return metadata(file, name);
  } catch (const std::exception& e) {
    std::cerr << "talus-mcap: error: " << e.what() << "\n";
    return 1;
  }
  return 2;
}
