#pragma once
// MCAP writer: chunked (optionally lz4/zstd compressed, every chunk with its CRC), a Message
// Index after every chunk, and at close the Data End (data section CRC), a summary (Schemas,
// Channels, Statistics, Chunk Indexes, Metadata Indexes), Summary Offsets and the Footer
// with the summary CRC.
//
// Schema, Channel and Metadata records go to the data section outside chunks, before the
// first chunk that needs them, so every complete chunk of a truncated file stays readable.
//
// Compression and file I/O can run on a background thread (WriterOptions::background): the
// caller's write() only copies the message into the open chunk. The queue to that thread is
// bounded (max_pending_bytes); beyond it write() blocks (back-pressure), never drops.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "talus/mcap/compression.hpp"
#include "talus/mcap/format.hpp"
#include "talus/mcap/sink.hpp"

namespace talus::mcap {

struct WriterOptions {
  Compression compression = Compression::Zstd;
  int compression_level = 3;                  // zstd 1..19, lz4 0..12
  std::size_t chunk_size = 1 << 20;           // uncompressed bytes after which a chunk closes
  std::string profile;                        // Header.profile ("" = none of the well-known ones)
  std::string library = "talus_mcap";         // Header.library
  bool background = false;                    // compress + write on a background thread
  std::size_t max_pending_bytes = 64u << 20;  // background queue bound
  bool sync_each_chunk = false;               // fdatasync after every chunk
};

struct WriterStats {
  uint64_t messages = 0;
  uint64_t chunks = 0;              // chunks handed to I/O
  uint64_t bytes_written = 0;       // file bytes written so far (I/O side)
  uint64_t uncompressed_bytes = 0;  // chunk records before compression
  uint64_t pending_bytes = 0;       // queued for the background thread
  uint64_t max_pending_bytes = 0;   // high-water mark of the queue
  uint64_t backpressure_waits = 0;  // write() calls that had to wait for the queue
};

class McapWriter {
 public:
  McapWriter(std::unique_ptr<Sink> sink, WriterOptions options);
  ~McapWriter();  // closes (best effort, errors logged to nowhere: call close() to see them)
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Identical schemas are written once; returns the id (>= 1).
  uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  uint16_t add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                       const KeyValues& metadata = {});

  void write(uint16_t channel_id, uint32_t sequence, uint64_t log_time, uint64_t publish_time, const void* data,
             std::size_t size);
  void write_metadata(const Metadata& metadata);

  // Closes the open chunk (if it holds anything) and hands it to I/O.
  void flush();
  // flush() if the open chunk is older than `age`: bounds what a crash can lose.
  void flush_if_older_than(std::chrono::nanoseconds age);
  // Writes everything, the summary and the footer. Throws IoError; idempotent.
  void close();
  bool closed() const { return closed_; }

  // A background I/O failure, if any (write()/flush() also throw it).
  std::optional<std::string> error() const;
  WriterStats stats() const;
  const std::string& sink_name() const { return sink_name_; }

 private:
  struct Item {
    std::vector<uint8_t> raw;  // ready records (schema, channel, metadata)
    bool is_metadata = false;
    std::string metadata_name;
    std::vector<uint8_t> chunk;  // uncompressed chunk records
    std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> index;
    uint64_t start_time = 0, end_time = 0;
    bool is_chunk = false;
  };

  void enqueue(Item&& item);
  void process(Item& item);  // I/O side
  void io_loop();
  void write_bytes(const uint8_t* p, std::size_t n);  // I/O side, keeps offset + data CRC
  void throw_if_failed() const;
  void finish();

  WriterOptions opts_;
  std::unique_ptr<Sink> sink_;
  std::string sink_name_;
  bool closed_ = false;

  // Caller side.
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::map<uint16_t, uint64_t> channel_counts_;
  Item open_;
  std::chrono::steady_clock::time_point chunk_opened_{};
  uint64_t message_count_ = 0;
  uint64_t first_time_ = UINT64_MAX, last_time_ = 0;
  uint32_t metadata_count_ = 0;

  // I/O side.
  std::unique_ptr<Compressor> compressor_;
  std::vector<uint8_t> scratch_;
  uint64_t offset_ = 0;
  uint32_t data_crc_ = 0;
  // The summary's Chunk Index records, encoded as each chunk closes (~180 B per chunk, about a
  // quarter of the decoded struct with its offset map): the one part of a trial's memory that
  // grows with its length, as the MCAP summary must list every chunk.
  std::vector<uint8_t> chunk_index_records_;
  uint32_t chunk_count_ = 0;
  std::vector<MetadataIndex> metadata_indexes_;

  // Shared.
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Item> queue_;
  bool stop_ = false;
  std::optional<std::string> error_;
  int error_errno_ = 0;
  WriterStats stats_;
  std::thread io_;
};

}  // namespace talus::mcap
