#pragma once
// Small MCAP files for the tests and the fuzz seeds, written with talus_trialfile's writer.
#include <cstdint>
#include <string>
#include <vector>

#include "talus/mcap/writer.hpp"

namespace talus::testing {

struct TestFile {
  std::vector<uint8_t> bytes;
  uint64_t messages = 0;
};

// Every contract type, `rounds` samples each (fill(n), n = 1..rounds), on the Talus topics,
// with the contracts' omgidl schemas; chunks of `chunk_size` bytes.
TestFile contract_file(mcap::Compression c, int rounds, std::size_t chunk_size = 4096);

}  // namespace talus::testing
