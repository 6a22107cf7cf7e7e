#include "talus/mcap/compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <cstring>
#include <stdexcept>

namespace talus::mcap {

const char* compression_name(Compression c) {
  switch (c) {
    case Compression::None:
      return "";
    case Compression::Lz4:
      return "lz4";
    case Compression::Zstd:
      return "zstd";
  }
  return "";
}

Compression parse_compression(const std::string& n) {
  if (n == "none" || n.empty()) return Compression::None;
  if (n == "lz4") return Compression::Lz4;
  if (n == "zstd") return Compression::Zstd;
  throw std::invalid_argument("compression '" + n + "' is not one of: none, lz4, zstd");
}

Compressor::Compressor(Compression c, int level) : kind_(c), level_(level) {
  if (c == Compression::Zstd) {
    zstd_ = ZSTD_createCCtx();
    if (!zstd_) throw std::bad_alloc();
  }
}

Compressor::~Compressor() {
  if (zstd_) ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd_));
}

void Compressor::compress(const uint8_t* in, std::size_t size, std::vector<uint8_t>& out) {
  switch (kind_) {
    case Compression::None:
      out.assign(in, in + size);
      return;
    case Compression::Zstd: {
      out.resize(ZSTD_compressBound(size));
      const std::size_t n = ZSTD_compressCCtx(static_cast<ZSTD_CCtx*>(zstd_), out.data(), out.size(), in, size, level_);
      if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
      out.resize(n);
      return;
    }
    case Compression::Lz4: {
      LZ4F_preferences_t prefs;
      std::memset(&prefs, 0, sizeof(prefs));
      prefs.frameInfo.contentSize = size;  // lets readers check the size before decoding
      prefs.compressionLevel = level_;
      out.resize(LZ4F_compressFrameBound(size, &prefs));
      const std::size_t n = LZ4F_compressFrame(out.data(), out.size(), in, size, &prefs);
      if (LZ4F_isError(n)) throw std::runtime_error(std::string("lz4 compression failed: ") + LZ4F_getErrorName(n));
      out.resize(n);
      return;
    }
  }
}

void decompress(const std::string& compression, const uint8_t* in, std::size_t size, uint64_t uncompressed_size,
                std::vector<uint8_t>& out) {
  // A chunk claims its own uncompressed size; refuse absurd claims instead of allocating them.
  // (Writers use chunks of a few MiB; no compressor here reaches 1:65536.)
  constexpr uint64_t kMaxChunk = uint64_t{256} << 20;
  if (uncompressed_size > kMaxChunk) {
    throw std::runtime_error("chunk claims " + std::to_string(uncompressed_size) +
                             " uncompressed bytes (limit 256 MiB)");
  }
  if (!compression.empty() && uncompressed_size > (uint64_t{size} + 64) * 65536) {
    throw std::runtime_error("chunk claims " + std::to_string(uncompressed_size) + " uncompressed bytes from " +
                             std::to_string(size) + " compressed ones");
  }
  if (compression.empty()) {
    if (size != uncompressed_size) {
      throw std::runtime_error("uncompressed chunk holds " + std::to_string(size) + " bytes but claims " +
                               std::to_string(uncompressed_size));
    }
    out.assign(in, in + size);
    return;
  }
  if (compression == "zstd") {
    const unsigned long long claimed = ZSTD_getFrameContentSize(in, size);
    if (claimed == ZSTD_CONTENTSIZE_ERROR) throw std::runtime_error("zstd: not a valid zstd frame");
    if (claimed != ZSTD_CONTENTSIZE_UNKNOWN && claimed != uncompressed_size) {
      throw std::runtime_error("zstd frame holds " + std::to_string(claimed) + " bytes but the chunk claims " +
                               std::to_string(uncompressed_size));
    }
    out.resize(static_cast<std::size_t>(uncompressed_size));
    const std::size_t n = ZSTD_decompress(out.data(), out.size(), in, size);
    if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
    if (n != uncompressed_size) {
      throw std::runtime_error("zstd produced " + std::to_string(n) + " bytes, chunk claims " +
                               std::to_string(uncompressed_size));
    }
    return;
  }
  if (compression == "lz4") {
    out.resize(static_cast<std::size_t>(uncompressed_size));
    LZ4F_dctx* ctx = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) throw std::bad_alloc();
    std::size_t produced = 0, consumed = 0;
    std::string error;
    while (true) {
      std::size_t dst = out.size() - produced;
      std::size_t src = size - consumed;
      const std::size_t r = LZ4F_decompress(ctx, out.data() + produced, &dst, in + consumed, &src, nullptr);
      if (LZ4F_isError(r)) {
        error = std::string("lz4: ") + LZ4F_getErrorName(r);
        break;
      }
      produced += dst;
      consumed += src;
      if (r == 0) break;  // frame complete
      if (src == 0 && dst == 0) {
        error = produced == out.size() ? "lz4 frame holds more data than the chunk claims" : "lz4 frame truncated";
        break;
      }
    }
    LZ4F_freeDecompressionContext(ctx);
    if (!error.empty()) throw std::runtime_error(error);
    if (produced != uncompressed_size) {
      throw std::runtime_error("lz4 produced " + std::to_string(produced) + " bytes, chunk claims " +
                               std::to_string(uncompressed_size));
    }
    return;
  }
  throw std::runtime_error("unknown chunk compression '" + compression + "' (supported: none, lz4, zstd)");
}

}  // namespace talus::mcap
