#include "talus/trialfile/recording_source.hpp"

#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <ostream>

#include "talus/mcap/cdr.hpp"
#include "talus/mcap/contracts.hpp"
#include "talus/mcap/idl.hpp"
#include "talus/mcap/reader.hpp"
#include "talus/mcap/table.hpp"
#include "talus/mcap/table_reader.hpp"

namespace talus::trialfile {
namespace {

namespace idl = mcap::idl;

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The schema of a contract type as this build's idl/ defines it, and its table columns.
struct ContractType {
  idl::Schema schema;
  const idl::Type* root = nullptr;
  std::unique_ptr<mcap::TableLayout> layout;
};
ContractType& contract_type(const std::string& type_name) {
  static std::mutex m;
  static std::map<std::string, ContractType> cache;
  std::lock_guard<std::mutex> lock(m);
  auto it = cache.find(type_name);
  if (it == cache.end()) {
    const auto* c = mcap::contracts::find(type_name);
    if (!c) throw RecordingError("'" + type_name + "' is not a Talus contract type");
    ContractType t;
    t.schema = idl::Schema::parse(c->idl, c->idl_file);
    t.root = &t.schema.root(type_name);  // (a Schema keeps its types in place when moved)
    t.layout = std::make_unique<mcap::TableLayout>(*t.root);
    it = cache.emplace(type_name, std::move(t)).first;
  }
  return it->second;
}

class McapSource : public RecordingSource {
 public:
  McapSource(const std::string& file, const RecordingRequest& what) : file_(file), what_(what) {
    try {
      mcap::ReadOptions ro;
      ro.allow_truncated = true;  // a recorder that was killed still left every complete chunk
      reader_ = std::make_unique<mcap::McapReader>(file, ro);
      if (reader_->truncated()) {
        warnings_.push_back(file + " is incomplete (" + reader_->truncation() + "); its complete chunks are read");
      }
      if (!reader_->channel_by_topic(what.topic)) {
        std::string have;
        for (const auto& [id, ch] : reader_->channels()) have += (have.empty() ? "" : ", ") + ch.topic;
        throw RecordingError(file + ": no channel " + what.topic +
                             " (the recording has: " + (have.empty() ? "no channels" : have) + ")");
      }
      cursor_.emplace(reader_->messages({what.topic}));
    } catch (const RecordingError&) {
      throw;
    } catch (const std::exception& e) {  // FormatError (with the file offset), IoError
      throw RecordingError(file + ": " + e.what());
    }
  }

  bool next(nlohmann::json& message) override {
    mcap::MessageView m;
    try {
      if (!cursor_->next(m)) {
        for (const auto& p : cursor_->report().problems) warnings_.push_back(file_ + ": " + p);
        return false;
      }
    } catch (const std::exception& e) {
      throw RecordingError(file_ + ": " + e.what());
    }
    ++count_;
    log_time_ = m.header.log_time;
    if (!m.schema || m.schema->name != what_.type_name) {
      throw RecordingError(position() + ": schema '" + (m.schema ? m.schema->name : std::string("(none)")) +
                           "', expected '" + what_.type_name + "'");
    }
    try {
      auto& s = schemas_[m.schema->id];
      if (!s) {
        s = std::make_unique<idl::Schema>(
            idl::Schema::parse(m.schema->data, file_ + ": schema '" + m.schema->name + "'"));
      }
      mcap::cdr::DecodeOptions o;
      o.enums_as_names = false;
      message = mcap::cdr::decode(s->root(what_.type_name), m.data, m.size, o);
    } catch (const std::exception& e) {  // SchemaError, cdr::DecodeError
      throw RecordingError(position() + ": " + e.what());
    }
    return true;
  }

  std::string position() const override {
    return file_ + ": message " + std::to_string(count_) + " on " + what_.topic + " (log time " +
           std::to_string(log_time_) + ")";
  }
  std::vector<std::string> warnings() const override { return warnings_; }

 private:
  std::string file_;
  RecordingRequest what_;
  std::unique_ptr<mcap::McapReader> reader_;
  std::optional<mcap::McapReader::Cursor> cursor_;
  std::map<uint16_t, std::unique_ptr<idl::Schema>> schemas_;
  uint64_t count_ = 0, log_time_ = 0;
  std::vector<std::string> warnings_;
};

class CsvSource : public RecordingSource {
 public:
  CsvSource(const std::string& file, const RecordingRequest& what) : file_(file), in_(file) {
    if (!in_) throw RecordingError(file + ": cannot open recording");
    const idl::Type& root = *contract_type(what.type_name).root;
    std::vector<std::string> header;
    if (!next_line(header)) throw RecordingError(file + ": no header row (an empty file?)");
    try {
      table_.emplace(root, header);
    } catch (const mcap::TableError& e) {
      throw RecordingError(position() + ": " + e.what() + " (docs/backends/replay.md)");
    }
    for (const auto& c : what.required_columns) {
      if (!table_->has_column(c)) throw RecordingError(position() + ": header has no " + c + " column");
    }
  }

  bool next(nlohmann::json& message) override {
    std::vector<std::string> cells;
    if (!next_line(cells)) return false;
    if (cells.size() != table_->width()) {
      throw RecordingError(position() + ": " + std::to_string(cells.size()) + " values, but the header has " +
                           std::to_string(table_->width()) + " columns");
    }
    try {
      message = table_->row(cells);
    } catch (const mcap::TableError& e) {
      throw RecordingError(position() + ": " + e.what());
    }
    return true;
  }

  std::string position() const override { return file_ + ":" + std::to_string(line_no_); }

 private:
  // The next line that is neither blank nor a comment (#), split into cells.
  bool next_line(std::vector<std::string>& cells) {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_no_;
      const auto b = line.find_first_not_of(" \t\r");
      if (b == std::string::npos || line[b] == '#') continue;
      cells = mcap::split_csv_line(line);
      return true;
    }
    return false;
  }

  std::string file_;
  std::ifstream in_;
  std::size_t line_no_ = 0;
  std::optional<mcap::TableReader> table_;
};

}  // namespace

std::unique_ptr<RecordingSource> open_mcap(const std::string& file, const RecordingRequest& what) {
  return std::make_unique<McapSource>(file, what);
}

std::unique_ptr<RecordingSource> open_csv(const std::string& file, const RecordingRequest& what) {
  return std::make_unique<CsvSource>(file, what);
}

std::unique_ptr<RecordingSource> open_recording(const std::string& file, const RecordingRequest& what) {
  return ends_with(file, ".mcap") ? open_mcap(file, what) : open_csv(file, what);
}

std::vector<std::string> table_columns(const std::string& type_name) {
  std::vector<std::string> names;
  for (const auto& c : contract_type(type_name).layout->columns()) names.push_back(c.name);
  return names;
}

void write_csv_header(std::ostream& out, const std::string& type_name) {
  std::string line;
  for (const auto& c : contract_type(type_name).layout->columns()) {
    line += (line.empty() ? "" : ",") + mcap::csv_escape(c.name);
  }
  out << line << '\n';
}

void write_csv_row(std::ostream& out, const std::string& type_name, const nlohmann::json& message) {
  std::vector<std::string> cells;
  contract_type(type_name).layout->row(message, cells);
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) line += (i ? "," : "") + mcap::csv_escape(cells[i]);
  out << line << '\n';
}

}  // namespace talus::trialfile
