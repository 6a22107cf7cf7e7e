#pragma once
// CRC-32 as MCAP uses it (ISO-HDLC: reflected polynomial 0xEDB88320, init and final xor
// 0xFFFFFFFF), computed by zlib. Incremental: crc = crc32_update(crc32_init(), ...); crc32_final(crc).
#include <cstddef>
#include <cstdint>

namespace talus::mcap {

constexpr uint32_t crc32_init() { return 0xFFFFFFFFu; }
uint32_t crc32_update(uint32_t state, const void* data, std::size_t size);
constexpr uint32_t crc32_final(uint32_t state) { return state ^ 0xFFFFFFFFu; }
inline uint32_t crc32(const void* data, std::size_t size) {
  return crc32_final(crc32_update(crc32_init(), data, size));
}

}  // namespace talus::mcap
