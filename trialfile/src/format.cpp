#include "talus/mcap/format.hpp"

#include <cstring>
#include <limits>

namespace talus::mcap {

const char* op_name(uint8_t op) {
  switch (static_cast<Op>(op)) {
    case Op::Header: return "Header";
    case Op::Footer: return "Footer";
    case Op::Schema: return "Schema";
    case Op::Channel: return "Channel";
    case Op::Message: return "Message";
    case Op::Chunk: return "Chunk";
    case Op::MessageIndex: return "MessageIndex";
    case Op::ChunkIndex: return "ChunkIndex";
    case Op::Attachment: return "Attachment";
    case Op::AttachmentIndex: return "AttachmentIndex";
    case Op::Statistics: return "Statistics";
    case Op::Metadata: return "Metadata";
    case Op::MetadataIndex: return "MetadataIndex";
    case Op::SummaryOffset: return "SummaryOffset";
    case Op::DataEnd: return "DataEnd";
  }
  return op >= 0x80 ? "private record" : "unknown record";
}

// ------------------------------------------------------------------ ByteWriter

void ByteWriter::str(const std::string& s) {
  if (s.size() > std::numeric_limits<uint32_t>::max()) throw std::length_error("MCAP string longer than 4 GiB");
  u32(static_cast<uint32_t>(s.size()));
  bytes(s.data(), s.size());
}

void ByteWriter::key_values(const KeyValues& m) {
  const std::size_t at = out_.size();
  u32(0);
  for (const auto& [k, v] : m) {
    str(k);
    str(v);
  }
  const uint64_t len = out_.size() - at - 4;
  if (len > std::numeric_limits<uint32_t>::max()) throw std::length_error("MCAP map longer than 4 GiB");
  for (int i = 0; i < 4; ++i) out_[at + i] = static_cast<uint8_t>(len >> (8 * i));
}

void ByteWriter::u16_u64_map(const std::map<uint16_t, uint64_t>& m) {
  u32(static_cast<uint32_t>(m.size() * 10));
  for (const auto& [k, v] : m) {
    u16(k);
    u64(v);
  }
}

std::size_t ByteWriter::begin_record(Op op) {
  const std::size_t start = out_.size();
  u8(static_cast<uint8_t>(op));
  u64(0);
  return start;
}

void ByteWriter::finish_record(std::size_t start) {
  const uint64_t len = out_.size() - start - kRecordPrefix;
  for (int i = 0; i < 8; ++i) out_[start + 1 + i] = static_cast<uint8_t>(len >> (8 * i));
}

// ------------------------------------------------------------------ encode

void encode(std::vector<uint8_t>& out, const Header& r) {
  ByteWriter w(out);
  const auto s = w.begin_record(Op::Header);
  w.str(r.profile);
  w.str(r.library);
  w.finish_record(s);
}

void encode(std::vector<uint8_t>& out, const Footer& r) {
  ByteWriter w(out);
  const auto s = w.begin_record(Op::Footer);
  w.u64(r.summary_start);
  w.u64(r.summary_offset_start);
  w.u32(r.summary_crc);
  w.finish_record(s);
}

void encode(std::vector<uint8_t>& out, const Schema& r) {
  ByteWriter w(out);
  const auto s = w.begin_record(Op::Schema);
  w.u16(r.id);
  w.str(r.name);
  w.str(r.encoding);
  w.str(r.data);  // uint32 length-prefixed bytes: same layout as a string
  w.finish_record(s);
}

void encode(std::vector<uint8_t>& out, const Channel& r) {
  ByteWriter w(out);
  const auto s = w.begin_record(Op::Channel);
  w.u16(r.id);
  w.u16(r.schema_id);
  w.str(r.topic);
  w.str(r.message_encoding);
  w.key_values(r.metadata);
  w.finish_record(s);
}

void encode_message(std::vector<uint8_t>& out, const MessageHeader& h, const void* data, std::size_t size) {
  ByteWriter w(out);
  w.u8(static_cast<uint8_t>(Op::Message));
  w.u64(kMessageHeaderSize + size);
  w.u16(h.channel_id);
  w.u32(h.sequence);
  w.u64(h.log_time);
  w.u64(h.publish_time);
  w.bytes(data, size);
}

void encode(std::vector<uint8_t>& out, const MessageIndex& r) {
  ByteWriter w(out);
  const auto s = w.begin_record(Op::MessageIndex);
  w.u16(r.channel_id);
  w.u32(static_cast<uint32_t>(r.records.size() * 16));
  for (const auto& [t, off] : r.records) {
    w.u64(t);
    w.u64(off);
  }
  w.finish_record(s);
}

void encode(std::vector<uint8_t>& out, const ChunkIndex& r) {
  ByteWriter w(out);
  const auto s = w.begin_record(Op::ChunkIndex);
  w.u64(r.message_start_time);
  w.u64(r.message_end_time);
  w.u64(r.chunk_start_offset);
  w.u64(r.chunk_length);
  w.u16_u64_map(r.message_index_offsets);
  w.u64(r.message_index_length);
  w.str(r.compression);
  w.u64(r.compressed_size);
  w.u64(r.uncompressed_size);
  w.finish_record(s);
}

void encode(std::vector<uint8_t>& out, const Statistics& r) {
  ByteWriter w(out);
  const auto s = w.begin_record(Op::Statistics);
  w.u64(r.message_count);
  w.u16(r.schema_count);
  w.u32(r.channel_count);
  w.u32(r.attachment_count);
  w.u32(r.metadata_count);
  w.u32(r.chunk_count);
  w.u64(r.message_start_time);
  w.u64(r.message_end_time);
  w.u16_u64_map(r.channel_message_counts);
  w.finish_record(s);
}

void encode(std::vector<uint8_t>& out, const Metadata& r) {
  ByteWriter w(out);
  const auto s = w.begin_record(Op::Metadata);
  w.str(r.name);
  w.key_values(r.metadata);
  w.finish_record(s);
}

void encode(std::vector<uint8_t>& out, const MetadataIndex& r) {
  ByteWriter w(out);
  const auto s = w.begin_record(Op::MetadataIndex);
  w.u64(r.offset);
  w.u64(r.length);
  w.str(r.name);
  w.finish_record(s);
}

void encode(std::vector<uint8_t>& out, const SummaryOffset& r) {
  ByteWriter w(out);
  const auto s = w.begin_record(Op::SummaryOffset);
  w.u8(r.group_opcode);
  w.u64(r.group_start);
  w.u64(r.group_length);
  w.finish_record(s);
}

void encode_data_end(std::vector<uint8_t>& out, uint32_t data_section_crc) {
  ByteWriter w(out);
  const auto s = w.begin_record(Op::DataEnd);
  w.u32(data_section_crc);
  w.finish_record(s);
}

void encode_chunk(std::vector<uint8_t>& out, const Chunk& h, const uint8_t* records, std::size_t size) {
  ByteWriter w(out);
  const auto s = w.begin_record(Op::Chunk);
  w.u64(h.message_start_time);
  w.u64(h.message_end_time);
  w.u64(h.uncompressed_size);
  w.u32(h.uncompressed_crc);
  w.str(h.compression);
  w.u64(size);
  w.bytes(records, size);
  w.finish_record(s);
}

// ------------------------------------------------------------------ ByteReader

void ByteReader::fail(const std::string& message) const {
  throw FormatError(std::string(what_) + " record at file offset " + std::to_string(base_) + ": " + message, offset());
}

void ByteReader::need(std::size_t n, const char* field) {
  if (n > size_ - pos_) {
    fail(std::string("field '") + field + "' needs " + std::to_string(n) + " bytes but only " +
         std::to_string(size_ - pos_) + " remain in the record");
  }
}

uint8_t ByteReader::u8(const char* f) {
  need(1, f);
  return p_[pos_++];
}
uint16_t ByteReader::u16(const char* f) {
  need(2, f);
  const auto v = static_cast<uint16_t>(read_le(p_ + pos_, 2));
  pos_ += 2;
  return v;
}
uint32_t ByteReader::u32(const char* f) {
  need(4, f);
  const auto v = static_cast<uint32_t>(read_le(p_ + pos_, 4));
  pos_ += 4;
  return v;
}
uint64_t ByteReader::u64(const char* f) {
  need(8, f);
  const auto v = read_le(p_ + pos_, 8);
  pos_ += 8;
  return v;
}
const uint8_t* ByteReader::take(std::size_t n, const char* f) {
  need(n, f);
  const uint8_t* p = p_ + pos_;
  pos_ += n;
  return p;
}
std::string ByteReader::str(const char* f) {
  const uint32_t n = u32(f);
  const uint8_t* p = take(n, f);
  return std::string(reinterpret_cast<const char*>(p), n);
}

KeyValues ByteReader::key_values(const char* f) {
  const uint32_t len = u32(f);
  need(len, f);
  ByteReader sub(p_ + pos_, len, offset(), what_);
  pos_ += len;
  KeyValues m;
  while (sub.remaining() > 0) {
    std::string k = sub.str(f);
    std::string v = sub.str(f);
    m[std::move(k)] = std::move(v);
  }
  return m;
}

std::map<uint16_t, uint64_t> ByteReader::u16_u64_map(const char* f) {
  const uint32_t len = u32(f);
  if (len % 10 != 0) fail(std::string("field '") + f + "' is " + std::to_string(len) + " bytes, not a multiple of 10");
  need(len, f);
  std::map<uint16_t, uint64_t> m;
  for (uint32_t i = 0; i < len / 10; ++i) {
    const uint16_t k = u16(f);
    m[k] = u64(f);
  }
  return m;
}

// ------------------------------------------------------------------ decode

Header decode_header(ByteReader& r) {
  Header h;
  h.profile = r.str("profile");
  h.library = r.str("library");
  return h;
}

Footer decode_footer(ByteReader& r) {
  Footer f;
  f.summary_start = r.u64("summary_start");
  f.summary_offset_start = r.u64("summary_offset_start");
  f.summary_crc = r.u32("summary_crc");
  return f;
}

Schema decode_schema(ByteReader& r) {
  Schema s;
  s.id = r.u16("id");
  s.name = r.str("name");
  s.encoding = r.str("encoding");
  s.data = r.str("data");
  return s;
}

Channel decode_channel(ByteReader& r) {
  Channel c;
  c.id = r.u16("id");
  c.schema_id = r.u16("schema_id");
  c.topic = r.str("topic");
  c.message_encoding = r.str("message_encoding");
  c.metadata = r.key_values("metadata");
  return c;
}

MessageHeader decode_message_header(ByteReader& r) {
  MessageHeader h;
  h.channel_id = r.u16("channel_id");
  h.sequence = r.u32("sequence");
  h.log_time = r.u64("log_time");
  h.publish_time = r.u64("publish_time");
  return h;
}

Chunk decode_chunk(ByteReader& r) {
  Chunk c;
  c.message_start_time = r.u64("message_start_time");
  c.message_end_time = r.u64("message_end_time");
  c.uncompressed_size = r.u64("uncompressed_size");
  c.uncompressed_crc = r.u32("uncompressed_crc");
  c.compression = r.str("compression");
  c.records_size = r.u64("records length");
  if (c.records_size > r.remaining()) {
    r.fail("records length " + std::to_string(c.records_size) + " exceeds the " + std::to_string(r.remaining()) +
           " bytes left in the record");
  }
  c.records = r.take(static_cast<std::size_t>(c.records_size), "records");
  return c;
}

MessageIndex decode_message_index(ByteReader& r) {
  MessageIndex m;
  m.channel_id = r.u16("channel_id");
  const uint32_t len = r.u32("records");
  if (len % 16 != 0) r.fail("records array is " + std::to_string(len) + " bytes, not a multiple of 16");
  if (len > r.remaining()) r.fail("records array length " + std::to_string(len) + " exceeds the record");
  m.records.reserve(len / 16);
  for (uint32_t i = 0; i < len / 16; ++i) {
    const uint64_t t = r.u64("log_time");
    m.records.emplace_back(t, r.u64("offset"));
  }
  return m;
}

ChunkIndex decode_chunk_index(ByteReader& r) {
  ChunkIndex c;
  c.message_start_time = r.u64("message_start_time");
  c.message_end_time = r.u64("message_end_time");
  c.chunk_start_offset = r.u64("chunk_start_offset");
  c.chunk_length = r.u64("chunk_length");
  c.message_index_offsets = r.u16_u64_map("message_index_offsets");
  c.message_index_length = r.u64("message_index_length");
  c.compression = r.str("compression");
  c.compressed_size = r.u64("compressed_size");
  c.uncompressed_size = r.u64("uncompressed_size");
  return c;
}

Statistics decode_statistics(ByteReader& r) {
  Statistics s;
  s.message_count = r.u64("message_count");
  s.schema_count = r.u16("schema_count");
  s.channel_count = r.u32("channel_count");
  s.attachment_count = r.u32("attachment_count");
  s.metadata_count = r.u32("metadata_count");
  s.chunk_count = r.u32("chunk_count");
  s.message_start_time = r.u64("message_start_time");
  s.message_end_time = r.u64("message_end_time");
  s.channel_message_counts = r.u16_u64_map("channel_message_counts");
  return s;
}

Metadata decode_metadata(ByteReader& r) {
  Metadata m;
  m.name = r.str("name");
  m.metadata = r.key_values("metadata");
  return m;
}

MetadataIndex decode_metadata_index(ByteReader& r) {
  MetadataIndex m;
  m.offset = r.u64("offset");
  m.length = r.u64("length");
  m.name = r.str("name");
  return m;
}

SummaryOffset decode_summary_offset(ByteReader& r) {
  SummaryOffset s;
  s.group_opcode = r.u8("group_opcode");
  s.group_start = r.u64("group_start");
  s.group_length = r.u64("group_length");
  return s;
}

uint32_t decode_data_end(ByteReader& r) { return r.u32("data_section_crc"); }

}  // namespace talus::mcap
