#pragma once
// The messages of one topic of a recorded trial, in file order, whatever the file:
//   - MCAP (talus-record, talus-sim --rig): the channel of `topic`, each CDR payload decoded
//     with the schema stored in the file;
//   - CSV (talus-export, or written by hand): one message per row, the columns as TableLayout
//     names them (the IDL member paths), read back by TableReader.
// Either way a message comes as the JSON of cdr::decode (enums as numbers); read_all<T>()
// turns them into contract types (talus/trialfile/contract_json.hpp). No DDS.
//
//   auto source = trialfile::open_recording("S07.mcap", {"talus/left/sensor_sample",
//                                                        msg::SensorSample::kTypeName});
//   std::vector<msg::SensorSample> samples = trialfile::read_all<msg::SensorSample>(*source);
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "talus/trialfile/contract_json.hpp"

namespace talus::trialfile {

// A recording that cannot be read as asked. what() starts with the file (and line or message).
class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RecordingRequest {
  std::string topic;                          // MCAP: the channel to read
  std::string type_name;                      // "talus::msg::SensorSample": schema of the messages
  std::vector<std::string> required_columns;  // CSV: columns the header must have
};

class RecordingSource {
 public:
  virtual ~RecordingSource() = default;
  // The next message; false after the last one. Throws RecordingError.
  virtual bool next(nlohmann::json& message) = 0;
  // Where the last message came from, for errors: "trial.csv:12", "trial.mcap: message 7 on
  // talus/left/sensor_sample (log time 1000000)".
  virtual std::string position() const = 0;
  // What was damaged but skipped (a truncated recording, a bad chunk), one line each.
  virtual std::vector<std::string> warnings() const { return {}; }
};

// By the file's extension: ".mcap" or else CSV. Throws RecordingError.
std::unique_ptr<RecordingSource> open_recording(const std::string& file, const RecordingRequest& what);
std::unique_ptr<RecordingSource> open_mcap(const std::string& file, const RecordingRequest& what);
std::unique_ptr<RecordingSource> open_csv(const std::string& file, const RecordingRequest& what);

// Every remaining message as T (members by name, talus/trialfile/contract_json.hpp).
template <class T>
std::vector<T> read_all(RecordingSource& source) {
  std::vector<T> out;
  nlohmann::json j;
  while (source.next(j)) {
    T m;
    try {
      from_json(j, m);
    } catch (const std::invalid_argument& e) {
      throw RecordingError(source.position() + ": " + e.what());
    }
    out.push_back(std::move(m));
  }
  return out;
}

// The columns of a contract's table (TableLayout of this build's schema): IDL member paths.
std::vector<std::string> table_columns(const std::string& type_name);

// Messages of type `type_name` (a contract) as CSV: the header and rows talus-export writes,
// without its mcap.* columns, from JSON messages in the shape above.
void write_csv_header(std::ostream& out, const std::string& type_name);
void write_csv_row(std::ostream& out, const std::string& type_name, const nlohmann::json& message);
template <class T>
void write_csv(std::ostream& out, const std::vector<T>& messages) {
  write_csv_header(out, T::kTypeName);
  for (const auto& m : messages) write_csv_row(out, T::kTypeName, to_json(m));
}

}  // namespace talus::trialfile
