#include "talus/mcap/writer.hpp"

#include <algorithm>

#include "talus/mcap/crc32.hpp"

namespace talus::mcap {

McapWriter::McapWriter(std::unique_ptr<Sink> sink, WriterOptions options)
    : opts_(std::move(options)), sink_(std::move(sink)), sink_name_(sink_->name()) {
  compressor_ = std::make_unique<Compressor>(opts_.compression, opts_.compression_level);
  data_crc_ = crc32_init();
  std::vector<uint8_t> head(kMagic, kMagic + 8);
  encode(head, Header{opts_.profile, opts_.library});
  write_bytes(head.data(), head.size());  // synchronous: an unwritable file fails here
  if (opts_.background) io_ = std::thread([this] { io_loop(); });
}

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {
  }
  if (io_.joinable()) {
    {
      std::lock_guard<std::mutex> l(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    io_.join();
  }
}

uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  for (const auto& s : schemas_) {
    if (s.name == name && s.encoding == encoding && s.data == data) return s.id;
  }
  if (schemas_.size() >= 0xFFFE) throw std::length_error("too many MCAP schemas");
  Schema s{static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data};
  Item it;
  encode(it.raw, s);
  schemas_.push_back(std::move(s));
  enqueue(std::move(it));
  return schemas_.back().id;
}

uint16_t McapWriter::add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                 const KeyValues& metadata) {
  if (schema_id != 0 && schema_id > schemas_.size()) throw std::invalid_argument("unknown MCAP schema id");
  if (channels_.size() >= 0xFFFF) throw std::length_error("too many MCAP channels");
  Channel c{static_cast<uint16_t>(channels_.size()), schema_id, topic, message_encoding, metadata};
  Item it;
  encode(it.raw, c);
  channels_.push_back(std::move(c));
  channel_counts_[channels_.back().id] = 0;
  enqueue(std::move(it));
  return channels_.back().id;
}

void McapWriter::write(uint16_t channel_id, uint32_t sequence, uint64_t log_time, uint64_t publish_time,
                       const void* data, std::size_t size) {
  if (closed_) throw std::logic_error("write() on a closed MCAP writer");
  if (channel_id >= channels_.size()) throw std::invalid_argument("unknown MCAP channel id");
  throw_if_failed();
  if (!open_.is_chunk) {
    open_.is_chunk = true;
    open_.start_time = log_time;
    open_.end_time = log_time;
    chunk_opened_ = std::chrono::steady_clock::now();
    open_.chunk.reserve(opts_.chunk_size + size + 64);
  }
  open_.index[channel_id].emplace_back(log_time, open_.chunk.size());
  encode_message(open_.chunk, MessageHeader{channel_id, sequence, log_time, publish_time}, data, size);
  open_.start_time = std::min(open_.start_time, log_time);
  open_.end_time = std::max(open_.end_time, log_time);
  ++message_count_;
  ++channel_counts_[channel_id];
  first_time_ = std::min(first_time_, log_time);
  last_time_ = std::max(last_time_, log_time);
  if (open_.chunk.size() >= opts_.chunk_size) flush();
}

void McapWriter::write_metadata(const Metadata& metadata) {
  if (closed_) throw std::logic_error("write_metadata() on a closed MCAP writer");
  // Metadata lives outside chunks; the open chunk goes first so records keep time order.
  flush();
  Item it;
  it.is_metadata = true;
  it.metadata_name = metadata.name;
  encode(it.raw, metadata);
  ++metadata_count_;
  enqueue(std::move(it));
}

void McapWriter::flush() {
  throw_if_failed();
  if (!open_.is_chunk) return;
  Item it = std::move(open_);
  open_ = Item{};
  enqueue(std::move(it));
}

void McapWriter::flush_if_older_than(std::chrono::nanoseconds age) {
  if (open_.is_chunk && std::chrono::steady_clock::now() - chunk_opened_ >= age) flush();
}

void McapWriter::enqueue(Item&& item) {
  const uint64_t bytes = item.raw.size() + item.chunk.size();
  if (!opts_.background) {
    throw_if_failed();
    try {
      process(item);
    } catch (const IoError& e) {
      std::lock_guard<std::mutex> l(mutex_);
      error_ = e.what();
      error_errno_ = e.error_number();
      throw;
    }
    return;
  }
  std::unique_lock<std::mutex> l(mutex_);
  if (stats_.pending_bytes + bytes > opts_.max_pending_bytes && !queue_.empty()) {
    ++stats_.backpressure_waits;
    cv_.wait(l, [&] { return error_ || queue_.empty() || stats_.pending_bytes + bytes <= opts_.max_pending_bytes; });
  }
  if (error_) throw IoError(*error_, error_errno_);
  stats_.pending_bytes += bytes;
  stats_.max_pending_bytes = std::max(stats_.max_pending_bytes, stats_.pending_bytes);
  queue_.push_back(std::move(item));
  l.unlock();
  cv_.notify_all();
}

void McapWriter::io_loop() {
  std::unique_lock<std::mutex> l(mutex_);
  while (true) {
    cv_.wait(l, [&] { return stop_ || !queue_.empty(); });
    if (queue_.empty()) {
      if (stop_) return;
      continue;
    }
    Item it = std::move(queue_.front());
    queue_.pop_front();
    const uint64_t bytes = it.raw.size() + it.chunk.size();
    const bool failed = error_.has_value();
    l.unlock();
    if (!failed) {
      try {
        process(it);
      } catch (const IoError& e) {
        std::lock_guard<std::mutex> g(mutex_);
        error_ = e.what();
        error_errno_ = e.error_number();
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> g(mutex_);
        error_ = e.what();
        error_errno_ = 0;
      }
    }
    l.lock();
    stats_.pending_bytes -= bytes;
    cv_.notify_all();
  }
}

void McapWriter::write_bytes(const uint8_t* p, std::size_t n) {
  sink_->write(p, n);
  data_crc_ = crc32_update(data_crc_, p, n);
  offset_ += n;
  std::lock_guard<std::mutex> l(mutex_);
  stats_.bytes_written = offset_;
}

void McapWriter::process(Item& it) {
  if (!it.is_chunk) {
    if (it.is_metadata) metadata_indexes_.push_back(MetadataIndex{offset_, it.raw.size(), it.metadata_name});
    write_bytes(it.raw.data(), it.raw.size());
    return;
  }
  Chunk h;
  h.message_start_time = it.start_time;
  h.message_end_time = it.end_time;
  h.uncompressed_size = it.chunk.size();
  h.uncompressed_crc = crc32(it.chunk.data(), it.chunk.size());
  h.compression = compression_name(compressor_->kind());
  compressor_->compress(it.chunk.data(), it.chunk.size(), scratch_);
  std::vector<uint8_t> out;
  out.reserve(scratch_.size() + 64 + it.index.size() * 32);
  encode_chunk(out, h, scratch_.data(), scratch_.size());
  ChunkIndex ci;
  ci.message_start_time = h.message_start_time;
  ci.message_end_time = h.message_end_time;
  ci.chunk_start_offset = offset_;
  ci.chunk_length = out.size();
  ci.compression = h.compression;
  ci.compressed_size = scratch_.size();
  ci.uncompressed_size = h.uncompressed_size;
  for (auto& [channel, records] : it.index) {
    ci.message_index_offsets[channel] = offset_ + out.size();
    encode(out, MessageIndex{channel, std::move(records)});
  }
  ci.message_index_length = offset_ + out.size() - (ci.chunk_start_offset + ci.chunk_length);
  write_bytes(out.data(), out.size());
  if (opts_.sync_each_chunk) sink_->sync();
  encode(chunk_index_records_, ci);
  ++chunk_count_;
  std::lock_guard<std::mutex> l(mutex_);
  ++stats_.chunks;
  stats_.uncompressed_bytes += h.uncompressed_size;
}

void McapWriter::throw_if_failed() const {
  std::lock_guard<std::mutex> l(mutex_);
  if (error_) throw IoError(*error_, error_errno_);
}

std::optional<std::string> McapWriter::error() const {
  std::lock_guard<std::mutex> l(mutex_);
  return error_;
}

WriterStats McapWriter::stats() const {
  std::lock_guard<std::mutex> l(mutex_);
  WriterStats s = stats_;
  s.messages = message_count_;
  return s;
}

void McapWriter::close() {
  if (closed_) return;
  closed_ = true;
  if (open_.is_chunk) {
    Item it = std::move(open_);
    open_ = Item{};
    enqueue(std::move(it));
  }
  if (io_.joinable()) {
    {
      std::lock_guard<std::mutex> l(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    io_.join();
  }
  throw_if_failed();
  finish();
}

void McapWriter::finish() {
  std::vector<uint8_t> end;
  encode_data_end(end, crc32_final(data_crc_));
  write_bytes(end.data(), end.size());

  const uint64_t summary_start = offset_;
  std::vector<uint8_t> s;
  std::vector<SummaryOffset> groups;
  auto group = [&](Op op, auto&& emit) {
    const std::size_t at = s.size();
    emit();
    if (s.size() > at) groups.push_back(SummaryOffset{static_cast<uint8_t>(op), summary_start + at, s.size() - at});
  };
  group(Op::Schema, [&] {
    for (const auto& x : schemas_) encode(s, x);
  });
  group(Op::Channel, [&] {
    for (const auto& x : channels_) encode(s, x);
  });
  group(Op::Statistics, [&] {
    Statistics st;
    st.message_count = message_count_;
    st.schema_count = static_cast<uint16_t>(schemas_.size());
    st.channel_count = static_cast<uint32_t>(channels_.size());
    st.metadata_count = metadata_count_;
    st.chunk_count = chunk_count_;
    st.message_start_time = message_count_ ? first_time_ : 0;
    st.message_end_time = message_count_ ? last_time_ : 0;
    st.channel_message_counts = channel_counts_;
    encode(s, st);
  });
  group(Op::ChunkIndex, [&] { s.insert(s.end(), chunk_index_records_.begin(), chunk_index_records_.end()); });
  group(Op::MetadataIndex, [&] {
    for (const auto& x : metadata_indexes_) encode(s, x);
  });
  const uint64_t summary_offset_start = summary_start + s.size();
  for (const auto& g : groups) encode(s, g);
  // Footer: the summary CRC covers the summary, the summary offsets and the footer up to
  // (and including) summary_offset_start.
  std::vector<uint8_t> footer;
  encode(footer, Footer{summary_start, summary_offset_start, 0});
  s.insert(s.end(), footer.begin(), footer.end() - 4);
  const uint32_t crc = crc32(s.data(), s.size());
  ByteWriter w(s);
  w.u32(crc);
  w.bytes(kMagic, 8);
  sink_->write(s.data(), s.size());
  offset_ += s.size();
  sink_->sync();
  sink_->close();
  std::lock_guard<std::mutex> l(mutex_);
  stats_.bytes_written = offset_;
}

}  // namespace talus::mcap
