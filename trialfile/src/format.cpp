#include "talus/mcap/format.hpp"

#include <cstring>
#include <limits>
#include <type_traits>

namespace talus::mcap {

const char* op_name(uint8_t op) {
  switch (static_cast<Op>(op)) {
    case Op::Header:
      return "Header";
    case Op::Footer:
      return "Footer";
    case Op::Schema:
      return "Schema";
    case Op::Channel:
      return "Channel";
    case Op::Message:
      return "Message";
    case Op::Chunk:
      return "Chunk";
    case Op::MessageIndex:
      return "MessageIndex";
    case Op::ChunkIndex:
      return "ChunkIndex";
    case Op::Attachment:
      return "Attachment";
    case Op::AttachmentIndex:
      return "AttachmentIndex";
    case Op::Statistics:
      return "Statistics";
    case Op::Metadata:
      return "Metadata";
    case Op::MetadataIndex:
      return "MetadataIndex";
    case Op::SummaryOffset:
      return "SummaryOffset";
    case Op::DataEnd:
      return "DataEnd";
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

// ------------------------------------------------------------------ record fields

namespace {

// Each record's fields in the order of the MCAP spec, written once for both directions: `io` is
// Put (encode) or Get (decode), called as io(field, "name"). The names appear in decode errors.
template <class R, class T>
using If = std::enable_if_t<std::is_same_v<std::remove_const_t<R>, T>>;

template <class Io, class R>
If<R, Header> fields(Io& io, R& r) {
  io(r.profile, "profile");
  io(r.library, "library");
}
template <class Io, class R>
If<R, Footer> fields(Io& io, R& r) {
  io(r.summary_start, "summary_start");
  io(r.summary_offset_start, "summary_offset_start");
  io(r.summary_crc, "summary_crc");
}
template <class Io, class R>
If<R, Schema> fields(Io& io, R& r) {
  io(r.id, "id");
  io(r.name, "name");
  io(r.encoding, "encoding");
  io(r.data, "data");  // uint32 length-prefixed bytes: same layout as a string
}
template <class Io, class R>
If<R, Channel> fields(Io& io, R& r) {
  io(r.id, "id");
  io(r.schema_id, "schema_id");
  io(r.topic, "topic");
  io(r.message_encoding, "message_encoding");
  io(r.metadata, "metadata");
}
template <class Io, class R>
If<R, MessageHeader> fields(Io& io, R& r) {
  io(r.channel_id, "channel_id");
  io(r.sequence, "sequence");
  io(r.log_time, "log_time");
  io(r.publish_time, "publish_time");
}
template <class Io, class R>
If<R, ChunkIndex> fields(Io& io, R& r) {
  io(r.message_start_time, "message_start_time");
  io(r.message_end_time, "message_end_time");
  io(r.chunk_start_offset, "chunk_start_offset");
  io(r.chunk_length, "chunk_length");
  io(r.message_index_offsets, "message_index_offsets");
  io(r.message_index_length, "message_index_length");
  io(r.compression, "compression");
  io(r.compressed_size, "compressed_size");
  io(r.uncompressed_size, "uncompressed_size");
}
template <class Io, class R>
If<R, Statistics> fields(Io& io, R& r) {
  io(r.message_count, "message_count");
  io(r.schema_count, "schema_count");
  io(r.channel_count, "channel_count");
  io(r.attachment_count, "attachment_count");
  io(r.metadata_count, "metadata_count");
  io(r.chunk_count, "chunk_count");
  io(r.message_start_time, "message_start_time");
  io(r.message_end_time, "message_end_time");
  io(r.channel_message_counts, "channel_message_counts");
}
template <class Io, class R>
If<R, Metadata> fields(Io& io, R& r) {
  io(r.name, "name");
  io(r.metadata, "metadata");
}
template <class Io, class R>
If<R, MetadataIndex> fields(Io& io, R& r) {
  io(r.offset, "offset");
  io(r.length, "length");
  io(r.name, "name");
}
template <class Io, class R>
If<R, SummaryOffset> fields(Io& io, R& r) {
  io(r.group_opcode, "group_opcode");
  io(r.group_start, "group_start");
  io(r.group_length, "group_length");
}
// The head of a Chunk, before its records.
template <class Io, class R>
If<R, Chunk> fields(Io& io, R& r) {
  io(r.message_start_time, "message_start_time");
  io(r.message_end_time, "message_end_time");
  io(r.uncompressed_size, "uncompressed_size");
  io(r.uncompressed_crc, "uncompressed_crc");
  io(r.compression, "compression");
}

// Field types are exact: a struct member of another width does not compile.
struct Put {
  ByteWriter& w;
  void operator()(const uint8_t& v, const char*) { w.u8(v); }
  void operator()(const uint16_t& v, const char*) { w.u16(v); }
  void operator()(const uint32_t& v, const char*) { w.u32(v); }
  void operator()(const uint64_t& v, const char*) { w.u64(v); }
  void operator()(const std::string& v, const char*) { w.str(v); }
  void operator()(const KeyValues& v, const char*) { w.key_values(v); }
  void operator()(const std::map<uint16_t, uint64_t>& v, const char*) { w.u16_u64_map(v); }
};
struct Get {
  ByteReader& r;
  void operator()(uint8_t& v, const char* f) { v = r.u8(f); }
  void operator()(uint16_t& v, const char* f) { v = r.u16(f); }
  void operator()(uint32_t& v, const char* f) { v = r.u32(f); }
  void operator()(uint64_t& v, const char* f) { v = r.u64(f); }
  void operator()(std::string& v, const char* f) { v = r.str(f); }
  void operator()(KeyValues& v, const char* f) { v = r.key_values(f); }
  void operator()(std::map<uint16_t, uint64_t>& v, const char* f) { v = r.u16_u64_map(f); }
};

template <class R>
void encode_record(std::vector<uint8_t>& out, Op op, const R& r) {
  ByteWriter w(out);
  Put put{w};
  const auto s = w.begin_record(op);
  fields(put, r);
  w.finish_record(s);
}

template <class R>
R decode_record(ByteReader& r) {
  R rec;
  Get get{r};
  fields(get, rec);
  return rec;
}

}  // namespace

// ------------------------------------------------------------------ encode

void encode(std::vector<uint8_t>& out, const Header& r) { encode_record(out, Op::Header, r); }
void encode(std::vector<uint8_t>& out, const Footer& r) { encode_record(out, Op::Footer, r); }
void encode(std::vector<uint8_t>& out, const Schema& r) { encode_record(out, Op::Schema, r); }
void encode(std::vector<uint8_t>& out, const Channel& r) { encode_record(out, Op::Channel, r); }
void encode(std::vector<uint8_t>& out, const ChunkIndex& r) { encode_record(out, Op::ChunkIndex, r); }
void encode(std::vector<uint8_t>& out, const Statistics& r) { encode_record(out, Op::Statistics, r); }
void encode(std::vector<uint8_t>& out, const Metadata& r) { encode_record(out, Op::Metadata, r); }
void encode(std::vector<uint8_t>& out, const MetadataIndex& r) { encode_record(out, Op::MetadataIndex, r); }
void encode(std::vector<uint8_t>& out, const SummaryOffset& r) { encode_record(out, Op::SummaryOffset, r); }

void encode_message(std::vector<uint8_t>& out, const MessageHeader& h, const void* data, std::size_t size) {
  ByteWriter w(out);
  Put put{w};
  w.u8(static_cast<uint8_t>(Op::Message));
  w.u64(kMessageHeaderSize + size);
  fields(put, h);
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

void encode_data_end(std::vector<uint8_t>& out, uint32_t data_section_crc) {
  ByteWriter w(out);
  const auto s = w.begin_record(Op::DataEnd);
  w.u32(data_section_crc);
  w.finish_record(s);
}

void encode_chunk(std::vector<uint8_t>& out, const Chunk& h, const uint8_t* records, std::size_t size) {
  ByteWriter w(out);
  Put put{w};
  const auto s = w.begin_record(Op::Chunk);
  fields(put, h);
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

Header decode_header(ByteReader& r) { return decode_record<Header>(r); }
Footer decode_footer(ByteReader& r) { return decode_record<Footer>(r); }
Schema decode_schema(ByteReader& r) { return decode_record<Schema>(r); }
Channel decode_channel(ByteReader& r) { return decode_record<Channel>(r); }
MessageHeader decode_message_header(ByteReader& r) { return decode_record<MessageHeader>(r); }
ChunkIndex decode_chunk_index(ByteReader& r) { return decode_record<ChunkIndex>(r); }
Statistics decode_statistics(ByteReader& r) { return decode_record<Statistics>(r); }
Metadata decode_metadata(ByteReader& r) { return decode_record<Metadata>(r); }
MetadataIndex decode_metadata_index(ByteReader& r) { return decode_record<MetadataIndex>(r); }
SummaryOffset decode_summary_offset(ByteReader& r) { return decode_record<SummaryOffset>(r); }

Chunk decode_chunk(ByteReader& r) {
  Chunk c = decode_record<Chunk>(r);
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

uint32_t decode_data_end(ByteReader& r) { return r.u32("data_section_crc"); }

}  // namespace talus::mcap
