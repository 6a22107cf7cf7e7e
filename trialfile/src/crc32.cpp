#include "talus/mcap/crc32.hpp"

#include <zlib.h>

namespace talus::mcap {

// zlib keeps the CRC with the final xor applied; the incremental state here is without it.
uint32_t crc32_update(uint32_t state, const void* data, std::size_t size) {
  return static_cast<uint32_t>(::crc32_z(state ^ 0xFFFFFFFFu, static_cast<const Bytef*>(data), size)) ^ 0xFFFFFFFFu;
}

}  // namespace talus::mcap
