#pragma once
// Chunk compression as the MCAP registry names it: "" (none), "lz4" (LZ4 frame format) and
// "zstd" (Zstandard frame).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace talus::mcap {

enum class Compression { None, Lz4, Zstd };

const char* compression_name(Compression c);                    // "", "lz4", "zstd"
Compression parse_compression(const std::string& config_name);  // "none" | "lz4" | "zstd"

// Reusable compressor (keeps its context between chunks).
class Compressor {
 public:
  Compressor(Compression c, int level);
  ~Compressor();
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;
  // Compresses `in` into `out` (replacing its content).
  void compress(const uint8_t* in, std::size_t size, std::vector<uint8_t>& out);
  Compression kind() const { return kind_; }

 private:
  Compression kind_;
  int level_;
  void* zstd_ = nullptr;
};

// Decompresses chunk records; throws std::runtime_error with the reason (unknown
// algorithm, corrupt stream, size mismatch).
void decompress(const std::string& compression, const uint8_t* in, std::size_t size, uint64_t uncompressed_size,
                std::vector<uint8_t>& out);

}  // namespace talus::mcap
