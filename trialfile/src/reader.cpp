#include "talus/mcap/reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "talus/mcap/compression.hpp"
#include "talus/mcap/crc32.hpp"
#include "talus/mcap/sink.hpp"
#include "talus/mcap/writer.hpp"

namespace talus::mcap {

// ------------------------------------------------------------------ Source

class Source {
 public:
  virtual ~Source() = default;
  virtual uint64_t size() const = 0;
  virtual void read(uint64_t offset, std::size_t n, uint8_t* out) const = 0;
};

namespace {

class FileSource : public Source {
 public:
  explicit FileSource(const std::string& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw IoError("cannot open " + path + ": " + describe_errno(errno), errno);
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd_);
      throw IoError("cannot read " + path + ": not a regular file", EINVAL);
    }
    size_ = static_cast<uint64_t>(st.st_size);
  }
  ~FileSource() override { ::close(fd_); }
  uint64_t size() const override { return size_; }
  void read(uint64_t offset, std::size_t n, uint8_t* out) const override {
    while (n > 0) {
      const ssize_t r = ::pread(fd_, out, n, static_cast<off_t>(offset));
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) throw IoError("cannot read " + path_ + ": " + describe_errno(errno), errno);
      if (r == 0) throw IoError("cannot read " + path_ + ": file shrank while reading", EIO);
      out += r;
      offset += static_cast<uint64_t>(r);
      n -= static_cast<std::size_t>(r);
    }
  }

 private:
  std::string path_;
  int fd_ = -1;
  uint64_t size_ = 0;
};

class MemorySource : public Source {
 public:
  explicit MemorySource(std::vector<uint8_t> b) : b_(std::move(b)) {}
  uint64_t size() const override { return b_.size(); }
  void read(uint64_t offset, std::size_t n, uint8_t* out) const override { std::memcpy(out, b_.data() + offset, n); }

 private:
  std::vector<uint8_t> b_;
};

std::string hex_bytes(const uint8_t* p, std::size_t n) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    if (i) s += ' ';
    s += d[p[i] >> 4];
    s += d[p[i] & 15];
  }
  return s;
}

std::string at(uint64_t off) { return "file offset " + std::to_string(off); }

}  // namespace

// ------------------------------------------------------------------ McapReader

McapReader::McapReader(const std::string& path, ReadOptions options)
    : name_(path), opts_(options), src_(std::make_unique<FileSource>(path)) {
  open();
}

McapReader::McapReader(std::vector<uint8_t> bytes, const std::string& name, ReadOptions options)
    : name_(name), opts_(options), src_(std::make_unique<MemorySource>(std::move(bytes))) {
  open();
}

McapReader::~McapReader() = default;
McapReader::McapReader(McapReader&&) noexcept = default;

uint64_t McapReader::file_size() const { return src_->size(); }

void McapReader::read_at(uint64_t offset, std::size_t n, std::vector<uint8_t>& out) const {
  out.resize(n);
  if (n) src_->read(offset, n, out.data());
}

void McapReader::open() {
  const uint64_t size = src_->size();
  std::vector<uint8_t> b;
  if (size < 8) throw FormatError(name_ + ": not an MCAP file: only " + std::to_string(size) + " bytes", 0);
  read_at(0, 8, b);
  if (std::memcmp(b.data(), kMagic, 8) != 0) {
    throw FormatError(name_ + ": not an MCAP file: wrong magic at file offset 0 (found " + hex_bytes(b.data(), 8) +
                          ", expected 89 4d 43 41 50 30 0d 0a)",
                      0);
  }
  if (size < 8 + kRecordPrefix) throw FormatError(name_ + ": truncated: the Header record is missing", 8);
  read_at(8, kRecordPrefix, b);
  if (b[0] != static_cast<uint8_t>(Op::Header)) {
    throw FormatError(name_ + ": the first record at file offset 8 is " + op_name(b[0]) + " (opcode " +
                          std::to_string(b[0]) + "), not the Header",
                      8);
  }
  const uint64_t hlen = read_le(b.data() + 1, 8);
  if (hlen > size - 8 - kRecordPrefix) throw FormatError(name_ + ": truncated inside the Header record", 8);
  read_at(8 + kRecordPrefix, static_cast<std::size_t>(hlen), b);
  ByteReader hr(b.data(), b.size(), 8 + kRecordPrefix, "Header");
  header_ = decode_header(hr);
  data_start_ = 8 + kRecordPrefix + hlen;

  // Footer + trailing magic.
  constexpr uint64_t kTail = kRecordPrefix + 20 + 8;
  if (size < data_start_ + kTail) {
    truncated_ = true;
    truncation_ = "file ends at " + std::to_string(size) + " bytes, before any footer";
  } else {
    read_at(size - kTail, kTail, b);
    if (std::memcmp(b.data() + kRecordPrefix + 20, kMagic, 8) != 0) {
      truncated_ = true;
      truncation_ = "no trailing magic at " + at(size - 8) + " (the writer did not finish: killed or out of space?)";
    } else if (b[0] != static_cast<uint8_t>(Op::Footer) || read_le(b.data() + 1, 8) != 20) {
      throw FormatError(name_ + ": trailing magic present but no Footer record at " + at(size - kTail), size - kTail);
    } else {
      ByteReader fr(b.data() + kRecordPrefix, 20, size - kTail + kRecordPrefix, "Footer");
      footer_ = decode_footer(fr);
    }
  }
  if (truncated_) {
    if (!opts_.allow_truncated) {
      throw FormatError(name_ + ": incomplete MCAP file: " + truncation_ +
                            ". Its complete chunks can be recovered with: talus-mcap recover " + name_ + " <out.mcap>",
                        size);
    }
    return;
  }
  read_summary();
}

void McapReader::read_summary() {
  const uint64_t size = src_->size();
  const uint64_t footer_at = size - (kRecordPrefix + 20 + 8);
  const Footer& f = *footer_;
  if (f.summary_start == 0) return;
  if (f.summary_start < data_start_ || f.summary_start > footer_at) {
    throw FormatError(
        name_ + ": footer summary_start " + std::to_string(f.summary_start) + " lies outside the file body", footer_at);
  }
  if (f.summary_offset_start != 0 && (f.summary_offset_start < f.summary_start || f.summary_offset_start > footer_at)) {
    throw FormatError(
        name_ + ": footer summary_offset_start " + std::to_string(f.summary_offset_start) + " lies outside the summary",
        footer_at);
  }
  std::vector<uint8_t> s;
  read_at(f.summary_start, static_cast<std::size_t>(footer_at - f.summary_start + kRecordPrefix + 16), s);
  if (opts_.validate_crcs && f.summary_crc != 0) {
    const uint32_t crc = crc32(s.data(), s.size());
    if (crc != f.summary_crc) {
      throw FormatError(name_ + ": summary CRC mismatch (computed " + std::to_string(crc) + ", footer says " +
                            std::to_string(f.summary_crc) + "): the summary section is corrupt",
                        f.summary_start);
    }
  }
  const std::size_t body = static_cast<std::size_t>(footer_at - f.summary_start);
  std::size_t pos = 0;
  while (pos < body) {
    const uint64_t off = f.summary_start + pos;
    if (body - pos < kRecordPrefix) throw FormatError(name_ + ": summary section: truncated record at " + at(off), off);
    const uint8_t op = s[pos];
    const uint64_t len = read_le(s.data() + pos + 1, 8);
    if (len > body - pos - kRecordPrefix) {
      throw FormatError(name_ + ": summary section: " + op_name(op) + " record at " + at(off) + " claims " +
                            std::to_string(len) + " bytes, past the footer",
                        off);
    }
    ByteReader r(s.data() + pos + kRecordPrefix, static_cast<std::size_t>(len), off, op_name(op));
    switch (static_cast<Op>(op)) {
      case Op::Schema:
        add_schema(decode_schema(r), off);
        break;
      case Op::Channel:
        add_channel(decode_channel(r), off);
        break;
      case Op::Statistics:
        statistics_ = decode_statistics(r);
        break;
      case Op::ChunkIndex:
        chunk_indexes_.push_back(decode_chunk_index(r));
        break;
      case Op::MetadataIndex:
        metadata_indexes_.push_back(decode_metadata_index(r));
        break;
      case Op::SummaryOffset: {
        const SummaryOffset so = decode_summary_offset(r);
        summary_offsets_[so.group_opcode] = so;
        break;
      }
      case Op::AttachmentIndex:
        break;
      default:
        if (op == 0) throw FormatError(name_ + ": summary section: invalid opcode 0x00 at " + at(off), off);
        break;  // unknown records are ignored, as the spec asks
    }
    pos += kRecordPrefix + static_cast<std::size_t>(len);
  }
  has_summary_ = true;
}

void McapReader::add_schema(Schema s, uint64_t offset) {
  if (s.id == 0) return;  // invalid by spec: ignored
  auto it = schemas_.find(s.id);
  if (it != schemas_.end()) {
    if (it->second.name != s.name || it->second.encoding != s.encoding || it->second.data != s.data) {
      throw FormatError(name_ + ": Schema " + std::to_string(s.id) + " at " + at(offset) +
                            " differs from an earlier Schema with the same id",
                        offset);
    }
    return;
  }
  schemas_.emplace(s.id, std::move(s));
}

void McapReader::add_channel(Channel c, uint64_t offset) {
  auto it = channels_.find(c.id);
  if (it != channels_.end()) {
    const Channel& o = it->second;
    if (o.topic != c.topic || o.schema_id != c.schema_id || o.message_encoding != c.message_encoding ||
        o.metadata != c.metadata) {
      throw FormatError(name_ + ": Channel " + std::to_string(c.id) + " at " + at(offset) +
                            " differs from an earlier Channel with the same id",
                        offset);
    }
    return;
  }
  channels_.emplace(c.id, std::move(c));
}

void McapReader::scan_definitions() {
  if (scanned_) return;
  scanned_ = true;
  Cursor c(*this, {});
  c.on_metadata = [this](const Metadata& m, uint64_t, uint64_t) { scanned_metadata_.push_back(m); };
  MessageView m;
  while (c.next(m)) {
  }
}

const std::map<uint16_t, Schema>& McapReader::schemas() {
  if (!has_summary_) scan_definitions();
  return schemas_;
}

const std::map<uint16_t, Channel>& McapReader::channels() {
  if (!has_summary_) scan_definitions();
  return channels_;
}

const Channel* McapReader::channel_by_topic(const std::string& topic) {
  for (const auto& [id, c] : channels()) {
    if (c.topic == topic) return &c;
  }
  return nullptr;
}

std::vector<Metadata> McapReader::metadata() {
  if (!has_summary_) {
    scan_definitions();
    return scanned_metadata_;
  }
  std::vector<Metadata> out;
  std::vector<uint8_t> b;
  const uint64_t limit = footer_->summary_start;
  for (const auto& mi : metadata_indexes_) {
    if (mi.length < kRecordPrefix || mi.offset < data_start_ || mi.offset > limit || mi.length > limit - mi.offset) {
      throw FormatError(name_ + ": Metadata Index '" + mi.name + "' points outside the data section (" + at(mi.offset) +
                            ", " + std::to_string(mi.length) + " bytes)",
                        mi.offset);
    }
    read_at(mi.offset, static_cast<std::size_t>(mi.length), b);
    if (b[0] != static_cast<uint8_t>(Op::Metadata) || read_le(b.data() + 1, 8) != mi.length - kRecordPrefix) {
      throw FormatError(
          name_ + ": Metadata Index '" + mi.name + "' does not point at a Metadata record (" + at(mi.offset) + ")",
          mi.offset);
    }
    ByteReader r(b.data() + kRecordPrefix, b.size() - kRecordPrefix, mi.offset, "Metadata");
    out.push_back(decode_metadata(r));
    if (out.back().name != mi.name) {
      throw FormatError(name_ + ": Metadata at " + at(mi.offset) + " is named '" + out.back().name +
                            "', its index says '" + mi.name + "'",
                        mi.offset);
    }
  }
  return out;
}

McapReader::Cursor McapReader::messages(const std::set<std::string>& topics) { return Cursor(*this, topics); }

// ------------------------------------------------------------------ Cursor

McapReader::Cursor::Cursor(McapReader& r, std::set<std::string> topics)
    : r_(r), topics_(std::move(topics)), pos_(r.data_start_) {
  data_crc_ = crc32_init();
  std::vector<uint8_t> head;
  r_.read_at(0, static_cast<std::size_t>(r.data_start_), head);
  data_crc_ = crc32_update(data_crc_, head.data(), head.size());
  report_.data_end_offset = r.data_start_;
}

void McapReader::Cursor::problem(const std::string& what) {
  if (!r_.opts_.allow_truncated && !r_.opts_.skip_bad_chunks) throw FormatError(r_.name_ + ": " + what, pos_);
  report_.problems.push_back(what);
}

bool McapReader::Cursor::next(MessageView& out) {
  while (!done_) {
    if (in_chunk_) {
      if (advance_in_chunk(out)) return true;
      continue;
    }
    if (!read_record()) {
      done_ = true;
      break;
    }
    // A message outside a chunk was decoded into record_.
    if (!record_.empty() && record_[0] == static_cast<uint8_t>(Op::Message)) {
      ByteReader br(record_.data() + kRecordPrefix, record_.size() - kRecordPrefix, pos_, "Message");
      // pos_ already advanced; offsets in messages are approximate for unchunked messages.
      MessageHeader h = decode_message_header(br);
      auto ch = r_.channels_.find(h.channel_id);
      if (ch == r_.channels_.end()) {
        problem("Message on channel " + std::to_string(h.channel_id) + " before its Channel record");
        continue;
      }
      if (!topics_.empty() && !topics_.count(ch->second.topic)) continue;
      out.channel = &ch->second;
      auto sc = r_.schemas_.find(ch->second.schema_id);
      out.schema = sc == r_.schemas_.end() ? nullptr : &sc->second;
      out.header = h;
      out.data = record_.data() + kRecordPrefix + kMessageHeaderSize;
      out.size = br.remaining();
      ++report_.messages;
      return true;
    }
  }
  return false;
}

// Reads the next data-section record at pos_; false at the end of the data section.
bool McapReader::Cursor::read_record() {
  record_.clear();
  const uint64_t size = r_.src_->size();
  const uint64_t end = r_.has_summary_ ? r_.footer_->summary_start : size;
  if (pos_ >= end) {
    if (r_.has_summary_ || !r_.truncated_) return false;
    problem("file ends at " + at(pos_) + " without a Data End record (truncated)");
    return false;
  }
  if (end - pos_ < kRecordPrefix) {
    problem("truncated record prefix at " + at(pos_) + " (" + std::to_string(end - pos_) + " bytes left)");
    return false;
  }
  uint8_t prefix[kRecordPrefix];
  r_.src_->read(pos_, kRecordPrefix, prefix);
  const uint8_t op = prefix[0];
  const uint64_t len = read_le(prefix + 1, 8);
  if (op == 0) {
    problem("invalid opcode 0x00 at " + at(pos_) + " (corrupt or zero-filled data)");
    return false;
  }
  if (len > end - pos_ - kRecordPrefix) {
    problem(std::string(op_name(op)) + " record at " + at(pos_) + " claims " + std::to_string(len) +
            " bytes but only " + std::to_string(end - pos_ - kRecordPrefix) + " remain (truncated)");
    return false;
  }
  const uint64_t rec_at = pos_;
  r_.read_at(pos_, static_cast<std::size_t>(kRecordPrefix + len), record_);
  pos_ += kRecordPrefix + len;
  const uint8_t* content = record_.data() + kRecordPrefix;
  const auto clen = static_cast<std::size_t>(len);
  if (on_record) on_record(op, rec_at, kRecordPrefix + len, false, content);

  if (op == static_cast<uint8_t>(Op::DataEnd)) {
    ByteReader br(content, clen, rec_at, "DataEnd");
    const uint32_t expected = decode_data_end(br);
    report_.reached_data_end = true;
    if (r_.opts_.validate_crcs && expected != 0) {
      const uint32_t got = crc32_final(data_crc_);
      report_.data_crc_checked = true;
      if (got != expected) {
        problem("data section CRC mismatch (computed " + std::to_string(got) + ", Data End says " +
                std::to_string(expected) + ")");
      }
    }
    record_.clear();
    return false;
  }
  if (op == static_cast<uint8_t>(Op::Footer)) {
    record_.clear();
    return false;  // a file without Data End / summary
  }
  data_crc_ = crc32_update(data_crc_, record_.data(), record_.size());
  report_.data_end_offset = pos_;

  try {
    ByteReader br(content, clen, rec_at + kRecordPrefix, op_name(op));
    switch (static_cast<Op>(op)) {
      case Op::Schema:
        r_.add_schema(decode_schema(br), rec_at);
        break;
      case Op::Channel:
        r_.add_channel(decode_channel(br), rec_at);
        break;
      case Op::Metadata:
        if (on_metadata) on_metadata(decode_metadata(br), rec_at, kRecordPrefix + len);
        break;
      case Op::Message:
        return true;  // handled by next()
      case Op::Chunk: {
        const Chunk c = decode_chunk(br);
        ++report_.chunks;
        try {
          decompress(c.compression, c.records, static_cast<std::size_t>(c.records_size), c.uncompressed_size, chunk_);
          if (r_.opts_.validate_crcs && c.uncompressed_crc != 0) {
            const uint32_t got = crc32(chunk_.data(), chunk_.size());
            if (got != c.uncompressed_crc) {
              throw std::runtime_error("CRC mismatch (computed " + std::to_string(got) + ", chunk says " +
                                       std::to_string(c.uncompressed_crc) + ")");
            }
          }
        } catch (const FormatError&) {
          throw;
        } catch (const std::exception& e) {
          ++report_.chunks_skipped;
          if (!r_.opts_.skip_bad_chunks) {
            throw FormatError(r_.name_ + ": Chunk at " + at(rec_at) + ": " + e.what(), rec_at);
          }
          report_.problems.push_back("Chunk at " + at(rec_at) + " skipped: " + e.what());
          break;
        }
        in_chunk_ = true;
        chunk_pos_ = 0;
        chunk_offset_ = rec_at;
        break;
      }
      default:
        break;  // Message Index, Attachment, private and future records: not needed here
    }
  } catch (const FormatError& e) {
    if (!r_.opts_.skip_bad_chunks && !r_.opts_.allow_truncated) throw;
    report_.problems.push_back(e.what());
  }
  record_.clear();
  return true;
}

bool McapReader::Cursor::advance_in_chunk(MessageView& out) {
  while (chunk_pos_ < chunk_.size()) {
    const uint64_t base = chunk_offset_;
    if (chunk_.size() - chunk_pos_ < kRecordPrefix) {
      in_chunk_ = false;
      problem("Chunk at " + at(base) + ": truncated record at uncompressed offset " + std::to_string(chunk_pos_));
      return false;
    }
    const uint8_t op = chunk_[chunk_pos_];
    const uint64_t len = read_le(chunk_.data() + chunk_pos_ + 1, 8);
    if (op == 0 || len > chunk_.size() - chunk_pos_ - kRecordPrefix) {
      in_chunk_ = false;
      problem("Chunk at " + at(base) + ": bad record (opcode " + std::to_string(op) + ", length " +
              std::to_string(len) + ") at uncompressed offset " + std::to_string(chunk_pos_));
      return false;
    }
    const uint8_t* content = chunk_.data() + chunk_pos_ + kRecordPrefix;
    const auto clen = static_cast<std::size_t>(len);
    const std::size_t rec_pos = chunk_pos_;
    chunk_pos_ += kRecordPrefix + clen;
    if (on_record) on_record(op, rec_pos, kRecordPrefix + len, true, content);
    const std::string where = "inside the Chunk at " + at(base) + ", uncompressed offset " + std::to_string(rec_pos);
    try {
      ByteReader br(content, clen, base, op_name(op));
      switch (static_cast<Op>(op)) {
        case Op::Schema:
          r_.add_schema(decode_schema(br), base);
          break;
        case Op::Channel:
          r_.add_channel(decode_channel(br), base);
          break;
        case Op::Message: {
          const MessageHeader h = decode_message_header(br);
          auto ch = r_.channels_.find(h.channel_id);
          if (ch == r_.channels_.end()) {
            problem("Message on channel " + std::to_string(h.channel_id) + " " + where + " comes before its Channel");
            break;
          }
          ++report_.messages;
          if (!topics_.empty() && !topics_.count(ch->second.topic)) break;
          out.channel = &ch->second;
          auto sc = r_.schemas_.find(ch->second.schema_id);
          out.schema = sc == r_.schemas_.end() ? nullptr : &sc->second;
          out.header = h;
          out.data = content + kMessageHeaderSize;
          out.size = br.remaining();
          return true;
        }
        default:
          break;
      }
    } catch (const FormatError& e) {
      problem(std::string(e.what()) + " (" + where + ")");
    }
  }
  in_chunk_ = false;
  return false;
}

// ------------------------------------------------------------------ validate

std::vector<std::string> validate(McapReader& reader) {
  std::vector<std::string> p;
  if (reader.truncated()) p.push_back("incomplete file: " + reader.truncation());
  if (!reader.has_summary()) p.push_back("no summary section (no index, statistics or metadata index)");
  struct SeenChunk {
    uint64_t offset, length;
    std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> messages;  // channel -> (log_time, offset)
  };
  std::vector<SeenChunk> chunks;
  std::map<uint64_t, MessageIndex> message_indexes;  // by file offset
  std::map<uint16_t, uint64_t> counts;
  uint64_t total = 0, metadata = 0;
  uint64_t first = UINT64_MAX, last = 0;
  auto cursor = reader.messages();
  cursor.on_record = [&](uint8_t op, uint64_t offset, uint64_t length, bool in_chunk, const uint8_t* content) {
    if (!in_chunk && op == static_cast<uint8_t>(Op::Chunk)) chunks.push_back({offset, length, {}});
    if (!in_chunk && op == static_cast<uint8_t>(Op::Metadata)) ++metadata;
    if (!in_chunk && op == static_cast<uint8_t>(Op::MessageIndex)) {
      try {
        ByteReader br(content, static_cast<std::size_t>(length - kRecordPrefix), offset, "MessageIndex");
        message_indexes[offset] = decode_message_index(br);
      } catch (const FormatError& e) {
        p.push_back(e.what());
      }
    }
    if (in_chunk && op == static_cast<uint8_t>(Op::Message) && !chunks.empty() && length >= kRecordPrefix + 8) {
      const uint16_t ch = static_cast<uint16_t>(read_le(content, 2));
      const uint64_t t = length >= kRecordPrefix + 14 ? read_le(content + 6, 8) : 0;
      chunks.back().messages[ch].emplace_back(t, offset);
    }
  };
  MessageView m;
  try {
    while (cursor.next(m)) {
      ++total;
      ++counts[m.channel->id];
      first = std::min(first, m.header.log_time);
      last = std::max(last, m.header.log_time);
    }
  } catch (const std::exception& e) {
    p.push_back(e.what());
    return p;
  }
  const auto& rep = cursor.report();
  for (const auto& s : rep.problems) p.push_back(s);
  if (!rep.reached_data_end) p.push_back("no Data End record");
  if (!reader.has_summary()) return p;

  const auto& idx = reader.chunk_indexes();
  if (idx.size() != chunks.size()) {
    p.push_back("summary has " + std::to_string(idx.size()) + " Chunk Index records for " +
                std::to_string(chunks.size()) + " chunks");
  }
  for (std::size_t i = 0; i < std::min(idx.size(), chunks.size()); ++i) {
    const auto& ci = idx[i];
    const auto& sc = chunks[i];
    const std::string who = "Chunk Index " + std::to_string(i);
    if (ci.chunk_start_offset != sc.offset || ci.chunk_length != sc.length) {
      p.push_back(who + " points at " + std::to_string(ci.chunk_start_offset) + "+" + std::to_string(ci.chunk_length) +
                  ", chunk is at " + std::to_string(sc.offset) + "+" + std::to_string(sc.length));
      continue;
    }
    uint64_t mi_len = 0;
    for (const auto& [ch, off] : ci.message_index_offsets) {
      auto it = message_indexes.find(off);
      if (it == message_indexes.end() || it->second.channel_id != ch) {
        p.push_back(who + ": no Message Index for channel " + std::to_string(ch) + " at " + std::to_string(off));
        continue;
      }
      auto want = sc.messages.find(ch);
      if (want == sc.messages.end() || want->second != it->second.records) {
        p.push_back(who + ": Message Index for channel " + std::to_string(ch) +
                    " does not list the chunk's messages (log_time, offset)");
      }
      mi_len += 9 + 2 + 4 + it->second.records.size() * 16;
    }
    if (ci.message_index_offsets.size() != sc.messages.size()) {
      p.push_back(who + ": indexes " + std::to_string(ci.message_index_offsets.size()) + " channels, chunk holds " +
                  std::to_string(sc.messages.size()));
    }
    if (mi_len != ci.message_index_length) {
      p.push_back(who + ": message_index_length " + std::to_string(ci.message_index_length) + ", records add up to " +
                  std::to_string(mi_len));
    }
  }
  if (const auto& st = reader.statistics()) {
    if (st->message_count != total) {
      p.push_back("Statistics: message_count " + std::to_string(st->message_count) + ", file holds " +
                  std::to_string(total));
    }
    if (st->chunk_count != chunks.size()) p.push_back("Statistics: chunk_count differs from the chunks in the file");
    if (st->metadata_count != metadata) p.push_back("Statistics: metadata_count differs from the Metadata records");
    for (const auto& [ch, n] : st->channel_message_counts) {
      const uint64_t got = counts.count(ch) ? counts[ch] : 0;
      if (got != n) {
        p.push_back("Statistics: channel " + std::to_string(ch) + " count " + std::to_string(n) + ", file holds " +
                    std::to_string(got));
      }
    }
    if (total && (st->message_start_time != first || st->message_end_time != last)) {
      p.push_back("Statistics: message start/end time differ from the messages");
    }
  } else {
    p.push_back("summary has no Statistics record");
  }
  try {
    if (reader.metadata().size() != reader.metadata_indexes().size()) p.push_back("Metadata Index mismatch");
  } catch (const std::exception& e) {
    p.push_back(e.what());
  }
  return p;
}

// ------------------------------------------------------------------ recover

RecoveryReport recover(const std::string& in, const std::string& out, const std::string& compression) {
  RecoveryReport rep;
  ReadOptions ro;
  ro.allow_truncated = true;
  ro.skip_bad_chunks = true;
  McapReader reader(in, ro);
  rep.source_was_complete = !reader.truncated();

  WriterOptions wo;
  wo.compression = parse_compression(compression);
  wo.library = "talus_mcap recover (from: " + reader.header().library + ")";
  wo.profile = reader.header().profile;
  McapWriter writer(std::make_unique<FileSink>(out), wo);

  std::map<uint16_t, uint16_t> schema_map, channel_map;
  auto cursor = reader.messages();
  std::vector<Metadata> metadata;
  cursor.on_metadata = [&](const Metadata& m, uint64_t, uint64_t) {
    writer.write_metadata(m);
    ++rep.metadata;
  };
  MessageView m;
  while (cursor.next(m)) {
    auto ch = channel_map.find(m.channel->id);
    if (ch == channel_map.end()) {
      uint16_t sid = 0;
      if (m.schema) {
        auto sm = schema_map.find(m.schema->id);
        if (sm == schema_map.end()) {
          sm = schema_map.emplace(m.schema->id, writer.add_schema(m.schema->name, m.schema->encoding, m.schema->data))
                   .first;
        }
        sid = sm->second;
      }
      ch = channel_map
               .emplace(m.channel->id,
                        writer.add_channel(sid, m.channel->topic, m.channel->message_encoding, m.channel->metadata))
               .first;
    }
    writer.write(ch->second, m.header.sequence, m.header.log_time, m.header.publish_time, m.data, m.size);
    ++rep.messages;
  }
  const auto& sr = cursor.report();
  rep.chunks = sr.chunks - sr.chunks_skipped;
  rep.chunks_skipped = sr.chunks_skipped;
  rep.problems = sr.problems;
  if (!reader.truncation().empty()) rep.problems.insert(rep.problems.begin(), reader.truncation());
  Metadata info;
  info.name = "recovery";
  info.metadata["source"] = in;
  info.metadata["source_complete"] = rep.source_was_complete ? "true" : "false";
  info.metadata["source_bytes"] = std::to_string(reader.file_size());
  info.metadata["source_bytes_used"] = std::to_string(sr.data_end_offset);
  info.metadata["messages_recovered"] = std::to_string(rep.messages);
  info.metadata["chunks_recovered"] = std::to_string(rep.chunks);
  info.metadata["chunks_skipped"] = std::to_string(rep.chunks_skipped);
  std::string problems;
  for (const auto& s : rep.problems) problems += s + "\n";
  info.metadata["problems"] = problems;
  writer.write_metadata(info);
  writer.close();
  return rep;
}

}  // namespace talus::mcap
