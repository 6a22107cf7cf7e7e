#include "exporter.hpp"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "talus/mcap/cdr.hpp"
#include "talus/mcap/idl.hpp"
#include "talus/mcap/reader.hpp"
#include "talus/mcap/sink.hpp"
#include "talus/mcap/table.hpp"

namespace talus::exporter {

namespace fs = std::filesystem;
namespace idl = mcap::idl;
namespace cdr = mcap::cdr;

std::string file_stem_of(const std::string& topic) {
  std::string s;
  for (char c : topic) {
    if (c == '/') s += "__";
    else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-') s += c;
    else s += '_';
  }
  while (s.rfind("__", 0) == 0) s = s.substr(2);
  return s.empty() ? "topic" : s;
}

namespace {

struct Channel {
  std::string topic, file;
  idl::Schema schema;
  const idl::Type* root = nullptr;
  std::unique_ptr<mcap::TableLayout> layout;
  std::ofstream out;
  uint64_t rows = 0;
};

const char* kLoader = R"m(function trial = load_trial(folder)
%LOAD_TRIAL  Loads a Talus trial exported by talus-export.
%   trial = load_trial('S07_20250101-101500_csv') returns a struct with one table per topic
%   (trial.talus__left__sensor_sample, ...) and the recording's metadata (trial.metadata).
%   Column names are the IDL member paths as in the file (e.g. 'truth.heel_position_m');
%   T.Properties.VariableUnits holds their units. 64-bit integers (times in ns, sequence
%   numbers) are read as int64/uint64 so no digit is lost. Needs MATLAB R2020b or newer.
if nargin < 1, folder = fileparts(mfilename('fullpath')); end
cols = readtable(fullfile(folder, 'columns.csv'), 'Delimiter', ',', 'TextType', 'string');
cols.unit(ismissing(cols.unit)) = "";
trial = struct();
files = unique(cols.file);
for k = 1:numel(files)
  f = fullfile(folder, files(k));
  sel = cols(cols.file == files(k), :);
  opts = detectImportOptions(f, 'Delimiter', ',', 'VariableNamingRule', 'preserve');
  for i = 1:height(sel)
    switch sel.type(i)
      case {"int64", "int32", "int16", "int8"}, opts = setvartype(opts, i, 'int64');
      case {"uint64", "uint32", "uint16", "uint8", "octet"}, opts = setvartype(opts, i, 'uint64');
      case {"string", "enum", "char"}, opts = setvartype(opts, i, 'string');
      case "boolean", opts = setvartype(opts, i, 'logical');
      otherwise, opts = setvartype(opts, i, 'double');
    end
  end
  T = readtable(f, opts);
  T.Properties.VariableUnits = cellstr(sel.unit)';
  [~, name] = fileparts(files(k));
  trial.(matlab.lang.makeValidName(name)) = T;
end
trial.metadata = jsondecode(fileread(fullfile(folder, 'metadata.json')));
end
)m";

}  // namespace

ExportReport export_trial(const ExportOptions& o) {
  mcap::ReadOptions ro;
  ro.allow_truncated = o.allow_truncated;
  ro.skip_bad_chunks = o.allow_truncated;
  mcap::McapReader reader(o.input, ro);
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) throw mcap::IoError("cannot create " + o.out_dir + ": " + ec.message(), ec.value());

  std::map<uint16_t, Channel> channels;
  for (const auto& [id, ch] : reader.channels()) {
    if (!o.topics.empty() && !o.topics.count(ch.topic)) continue;
    const auto sc = reader.schemas().find(ch.schema_id);
    if (sc == reader.schemas().end() || sc->second.encoding != "omgidl" || ch.message_encoding != "cdr") {
      throw std::runtime_error(o.input + ": channel " + ch.topic + " is not CDR with an omgidl schema (schema " +
                               (sc == reader.schemas().end() ? "missing" : "'" + sc->second.encoding + "'") + ")");
    }
    Channel c;
    c.topic = ch.topic;
    c.file = file_stem_of(ch.topic) + ".csv";
    try {
      c.schema = idl::Schema::parse(sc->second.data, o.input + ": schema '" + sc->second.name + "'");
      c.root = &c.schema.root(sc->second.name);
    } catch (const idl::SchemaError& e) {
      throw std::runtime_error(std::string("wrong schema for channel ") + ch.topic + ": " + e.what());
    }
    c.layout = std::make_unique<mcap::TableLayout>(*c.root);
    channels.emplace(id, std::move(c));
  }
  for (const auto& t : o.topics) {
    bool found = false;
    for (const auto& [id, c] : channels) found = found || c.topic == t;
    if (!found) throw std::runtime_error(o.input + " has no channel " + t);
  }
  cdr::DecodeOptions dopt;
  dopt.enums_as_names = !o.enums_as_numbers;
  auto decode = [&](Channel& c, const mcap::MessageView& m) {
    try {
      return cdr::decode(*c.root, m.data, m.size, dopt);
    } catch (const cdr::DecodeError& e) {
      throw std::runtime_error(o.input + ": " + c.topic + " message with log time " +
                               std::to_string(m.header.log_time) + ": " + e.what());
    }
  };
  // Unbounded sequences need their longest length before the columns are fixed.
  bool observe = false;
  for (auto& [id, c] : channels) observe = observe || c.layout->needs_observation();
  if (observe) {
    auto cur = reader.messages(o.topics);
    mcap::MessageView m;
    while (cur.next(m)) {
      auto it = channels.find(m.channel->id);
      if (it != channels.end() && it->second.layout->needs_observation())
        it->second.layout->observe(decode(it->second, m));
    }
  }
  std::ofstream cols((fs::path(o.out_dir) / "columns.csv").string());
  cols << "file,column,unit,type\n";
  for (auto& [id, c] : channels) {
    c.out.open((fs::path(o.out_dir) / c.file).string());
    if (!c.out) throw mcap::IoError("cannot write " + (fs::path(o.out_dir) / c.file).string(), errno);
    // "mcap." cannot clash with a member path: IDL names have no dots.
    c.out << "mcap.log_time_ns,mcap.publish_time_ns,mcap.sequence";
    cols << c.file << ",mcap.log_time_ns,ns,uint64\n"
         << c.file << ",mcap.publish_time_ns,ns,uint64\n"
         << c.file << ",mcap.sequence,,uint32\n";
    for (const auto& col : c.layout->columns()) {
      c.out << ',' << mcap::csv_escape(col.name);
      cols << c.file << ',' << mcap::csv_escape(col.name) << ',' << mcap::csv_escape(col.unit) << ',' << col.type
           << '\n';
    }
    c.out << '\n';
  }
  ExportReport rep;
  std::vector<std::string> cells;
  auto cur = reader.messages(o.topics);
  mcap::MessageView m;
  while (cur.next(m)) {
    auto it = channels.find(m.channel->id);
    if (it == channels.end()) continue;
    Channel& c = it->second;
    c.layout->row(decode(c, m), cells);
    c.out << m.header.log_time << ',' << m.header.publish_time << ',' << m.header.sequence;
    for (const auto& s : cells) c.out << ',' << mcap::csv_escape(s);
    c.out << '\n';
    ++c.rows;
    ++rep.messages;
  }
  for (auto& [id, c] : channels) {
    c.out.close();
    if (!c.out) throw mcap::IoError("cannot write " + c.file + " (disk full?)", errno);
    ++rep.files;
  }
  nlohmann::json md = nlohmann::json::object();
  md["source"] = o.input;
  md["records"] = nlohmann::json::array();
  for (const auto& rec : reader.metadata()) md["records"].push_back({{"name", rec.name}, {"metadata", rec.metadata}});
  if (reader.truncated()) md["incomplete"] = reader.truncation();
  for (const auto& p : cur.report().problems) md["problems"].push_back(p);
  std::ofstream(fs::path(o.out_dir) / "metadata.json") << md.dump(1) << "\n";
  std::ofstream(fs::path(o.out_dir) / "load_trial.m") << kLoader;
  return rep;
}

}  // namespace talus::exporter
