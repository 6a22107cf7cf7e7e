#pragma once
// MCAP records (https://mcap.dev/spec, major version 0) and their little-endian serialization.
// Everything here is plain data plus bounds-checked encoding; no I/O.
#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace talus::mcap {

inline constexpr uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
inline constexpr std::size_t kRecordPrefix = 1 + 8;  // opcode + uint64 content length

enum class Op : uint8_t {
  Header = 0x01,
  Footer = 0x02,
  Schema = 0x03,
  Channel = 0x04,
  Message = 0x05,
  Chunk = 0x06,
  MessageIndex = 0x07,
  ChunkIndex = 0x08,
  Attachment = 0x09,
  AttachmentIndex = 0x0A,
  Statistics = 0x0B,
  Metadata = 0x0C,
  MetadataIndex = 0x0D,
  SummaryOffset = 0x0E,
  DataEnd = 0x0F,
};
const char* op_name(uint8_t op);

// A malformed or unreadable file. `what()` names the file offset and what was wrong there.
class FormatError : public std::runtime_error {
 public:
  FormatError(const std::string& message, uint64_t offset) : std::runtime_error(message), offset_(offset) {}
  uint64_t offset() const { return offset_; }

 private:
  uint64_t offset_;
};

// Map<string, string>: kept ordered so files are reproducible; keys are unique.
using KeyValues = std::map<std::string, std::string>;

struct Header {
  std::string profile;
  std::string library;
};

struct Footer {
  uint64_t summary_start = 0;
  uint64_t summary_offset_start = 0;
  uint32_t summary_crc = 0;
};

struct Schema {
  uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::string data;
};

struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;
  KeyValues metadata;
};

// A message as found in a file: `data` points into the reader's buffer.
struct MessageHeader {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0;
  uint64_t publish_time = 0;
};
inline constexpr std::size_t kMessageHeaderSize = 2 + 4 + 8 + 8;

struct Chunk {
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  uint64_t uncompressed_size = 0;
  uint32_t uncompressed_crc = 0;
  std::string compression;
  const uint8_t* records = nullptr;  // compressed records, into the reader's buffer
  uint64_t records_size = 0;
};

struct MessageIndex {
  uint16_t channel_id = 0;
  std::vector<std::pair<uint64_t, uint64_t>> records;  // (log_time, offset in uncompressed chunk)
};

struct ChunkIndex {
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  uint64_t chunk_start_offset = 0;
  uint64_t chunk_length = 0;
  std::map<uint16_t, uint64_t> message_index_offsets;
  uint64_t message_index_length = 0;
  std::string compression;
  uint64_t compressed_size = 0;
  uint64_t uncompressed_size = 0;
};

struct Statistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0;
  uint32_t attachment_count = 0;
  uint32_t metadata_count = 0;
  uint32_t chunk_count = 0;
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

struct Metadata {
  std::string name;
  KeyValues metadata;
};

struct MetadataIndex {
  uint64_t offset = 0;
  uint64_t length = 0;
  std::string name;
};

struct SummaryOffset {
  uint8_t group_opcode = 0;
  uint64_t group_start = 0;
  uint64_t group_length = 0;
};

// ------------------------------------------------------------------ encoding

class ByteWriter {
 public:
  explicit ByteWriter(std::vector<uint8_t>& out) : out_(out) {}
  void u8(uint8_t v) { out_.push_back(v); }
  void u16(uint16_t v) { le(v, 2); }
  void u32(uint32_t v) { le(v, 4); }
  void u64(uint64_t v) { le(v, 8); }
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const uint8_t*>(p);
    out_.insert(out_.end(), b, b + n);
  }
  void str(const std::string& s);
  void key_values(const KeyValues& m);
  void u16_u64_map(const std::map<uint16_t, uint64_t>& m);
  // Starts a record; finish_record() fills in its content length.
  std::size_t begin_record(Op op);
  void finish_record(std::size_t start);
  std::size_t size() const { return out_.size(); }

 private:
  void le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  std::vector<uint8_t>& out_;
};

// Serialized records, each complete with opcode and length prefix, appended to `out`.
void encode(std::vector<uint8_t>& out, const Header& r);
void encode(std::vector<uint8_t>& out, const Footer& r);
void encode(std::vector<uint8_t>& out, const Schema& r);
void encode(std::vector<uint8_t>& out, const Channel& r);
void encode_message(std::vector<uint8_t>& out, const MessageHeader& h, const void* data, std::size_t size);
void encode(std::vector<uint8_t>& out, const MessageIndex& r);
void encode(std::vector<uint8_t>& out, const ChunkIndex& r);
void encode(std::vector<uint8_t>& out, const Statistics& r);
void encode(std::vector<uint8_t>& out, const Metadata& r);
void encode(std::vector<uint8_t>& out, const MetadataIndex& r);
void encode(std::vector<uint8_t>& out, const SummaryOffset& r);
void encode_data_end(std::vector<uint8_t>& out, uint32_t data_section_crc);
// Chunk record with already-compressed `records`.
void encode_chunk(std::vector<uint8_t>& out, const Chunk& header, const uint8_t* records, std::size_t size);

// ------------------------------------------------------------------ decoding

// Reads the content of one record; every read is bounds-checked against the content and
// a short read throws FormatError naming the record, field and absolute file offset.
class ByteReader {
 public:
  ByteReader(const uint8_t* data, std::size_t size, uint64_t file_offset, const char* what)
      : p_(data), size_(size), base_(file_offset), what_(what) {}
  uint8_t u8(const char* field);
  uint16_t u16(const char* field);
  uint32_t u32(const char* field);
  uint64_t u64(const char* field);
  std::string str(const char* field);
  const uint8_t* take(std::size_t n, const char* field);
  KeyValues key_values(const char* field);
  std::map<uint16_t, uint64_t> u16_u64_map(const char* field);
  std::size_t remaining() const { return size_ - pos_; }
  std::size_t pos() const { return pos_; }
  uint64_t offset() const { return base_ + pos_; }
  [[noreturn]] void fail(const std::string& message) const;

 private:
  void need(std::size_t n, const char* field);
  const uint8_t* p_;
  std::size_t size_;
  std::size_t pos_ = 0;
  uint64_t base_;
  const char* what_;
};

Header decode_header(ByteReader& r);
Footer decode_footer(ByteReader& r);
Schema decode_schema(ByteReader& r);
Channel decode_channel(ByteReader& r);
MessageHeader decode_message_header(ByteReader& r);  // r then holds the payload
Chunk decode_chunk(ByteReader& r);
MessageIndex decode_message_index(ByteReader& r);
ChunkIndex decode_chunk_index(ByteReader& r);
Statistics decode_statistics(ByteReader& r);
Metadata decode_metadata(ByteReader& r);
MetadataIndex decode_metadata_index(ByteReader& r);
SummaryOffset decode_summary_offset(ByteReader& r);
uint32_t decode_data_end(ByteReader& r);

inline uint64_t read_le(const uint8_t* p, int n) {
  uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

}  // namespace talus::mcap
