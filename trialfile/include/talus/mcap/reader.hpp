#pragma once
// MCAP reader for recordings: checks magic, header, footer and the summary (with its CRC),
// then reads messages in file order, one chunk in memory at a time, checking every chunk's
// CRC and the data section CRC. Every problem is a FormatError naming the file offset.
//
//   talus::mcap::McapReader reader("trial.mcap");
//   auto cursor = reader.messages({"talus/left/sensor_sample"});
//   talus::mcap::MessageView m;
//   while (cursor.next(m)) { ... m.header.log_time, m.data, m.size ... }
//
// A truncated file (recorder killed) opens only with ReadOptions::allow_truncated; its
// cursor then yields every message of every complete, CRC-valid chunk and stops at the
// damaged tail; report() says what was left out. recover() writes such a file anew.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "talus/mcap/format.hpp"

namespace talus::mcap {

struct ReadOptions {
  bool validate_crcs = true;
  bool allow_truncated = false;  // open a file without a valid footer, read what is complete
  bool skip_bad_chunks = false;  // tolerant scan: skip a chunk that fails CRC/decompression
};

struct MessageView {
  const Channel* channel = nullptr;
  const Schema* schema = nullptr;  // nullptr for schema id 0
  MessageHeader header;
  const uint8_t* data = nullptr;  // valid until the next call to next()
  std::size_t size = 0;
};

// What a scan found beyond the messages themselves.
struct ScanReport {
  uint64_t messages = 0;
  uint64_t chunks = 0;
  uint64_t chunks_skipped = 0;        // failed CRC / decompression (skip_bad_chunks)
  std::vector<std::string> problems;  // one line each, with file offsets
  bool reached_data_end = false;      // the Data End record was found
  uint64_t data_end_offset = 0;       // where the last complete data-section record ends
  bool data_crc_checked = false;
};

class Source;

class McapReader {
 public:
  explicit McapReader(const std::string& path, ReadOptions options = {});
  // Reads from memory (tests, fuzzing). `name` appears in messages.
  McapReader(std::vector<uint8_t> bytes, const std::string& name, ReadOptions options = {});
  ~McapReader();
  McapReader(McapReader&&) noexcept;

  const std::string& name() const { return name_; }
  uint64_t file_size() const;
  const Header& header() const { return header_; }
  bool truncated() const { return truncated_; }                  // no valid footer
  const std::string& truncation() const { return truncation_; }  // why, if truncated
  bool has_summary() const { return has_summary_; }
  const std::optional<Footer>& footer() const { return footer_; }

  // From the summary when there is one, else from a scan of the whole file.
  const std::map<uint16_t, Schema>& schemas();
  const std::map<uint16_t, Channel>& channels();
  std::vector<Metadata> metadata();
  const std::optional<Statistics>& statistics() const { return statistics_; }
  const std::vector<ChunkIndex>& chunk_indexes() const { return chunk_indexes_; }
  const std::vector<MetadataIndex>& metadata_indexes() const { return metadata_indexes_; }
  const std::map<uint8_t, SummaryOffset>& summary_offsets() const { return summary_offsets_; }
  const Channel* channel_by_topic(const std::string& topic);

  class Cursor {
   public:
    bool next(MessageView& out);
    const ScanReport& report() const { return report_; }
    // Every record seen, in file order (including those inside chunks, flagged so).
    std::function<void(uint8_t op, uint64_t offset, uint64_t length, bool in_chunk, const uint8_t* content)> on_record;
    std::function<void(const Metadata&, uint64_t offset, uint64_t length)> on_metadata;

   private:
    friend class McapReader;
    Cursor(McapReader& r, std::set<std::string> topics);
    bool advance_in_chunk(MessageView& out);
    bool read_record();
    void problem(const std::string& what);
    McapReader& r_;
    std::set<std::string> topics_;
    std::set<uint16_t> wanted_;
    uint64_t pos_ = 0;
    uint32_t data_crc_;
    bool done_ = false;
    std::vector<uint8_t> record_;
    std::vector<uint8_t> chunk_;
    std::size_t chunk_pos_ = 0;
    uint64_t chunk_offset_ = 0;
    bool in_chunk_ = false;
    ScanReport report_;
  };

  // Messages in file order, only of `topics` if not empty.
  Cursor messages(const std::set<std::string>& topics = {});
  ReadOptions& options() { return opts_; }

 private:
  void open();
  void read_summary();
  void scan_definitions();
  void add_schema(Schema s, uint64_t offset);
  void add_channel(Channel c, uint64_t offset);
  void read_at(uint64_t offset, std::size_t n, std::vector<uint8_t>& out) const;

  std::string name_;
  ReadOptions opts_;
  std::unique_ptr<Source> src_;
  Header header_;
  uint64_t data_start_ = 0;  // after magic + header
  bool truncated_ = false;
  std::string truncation_;
  bool has_summary_ = false;
  bool scanned_ = false;
  std::optional<Footer> footer_;
  std::map<uint16_t, Schema> schemas_;
  std::map<uint16_t, Channel> channels_;
  std::optional<Statistics> statistics_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;
  std::map<uint8_t, SummaryOffset> summary_offsets_;
  std::vector<Metadata> scanned_metadata_;
};

// Full structural check of a finished file, beyond what reading needs: every chunk CRC, the
// data section and summary CRCs, chunk indexes against the chunks, message indexes against
// the messages, statistics against the counts. Returns problems (empty = valid).
std::vector<std::string> validate(McapReader& reader);

struct RecoveryReport {
  uint64_t messages = 0;
  uint64_t chunks = 0;
  uint64_t chunks_skipped = 0;
  uint64_t metadata = 0;
  bool source_was_complete = false;
  std::vector<std::string> problems;
};
// Writes a complete, indexed copy of `in` (possibly truncated or with corrupt chunks) to
// `out`: every message of every complete, CRC-valid chunk, every schema, channel and
// metadata record, plus a "recovery" metadata record saying what happened.
RecoveryReport recover(const std::string& in, const std::string& out, const std::string& compression = "zstd");

}  // namespace talus::mcap
