#pragma once
// How many times the calling thread called operator new, in the programs that link the
// `talus_heap_count` object library (talus-bridge, talus-controller): their 1 kHz threads
// count their own allocations per tick in the real process, the DDS write and take included
// (issue 14; ./talus bench reports them). It replaces the global operator new of the program
// with malloc plus one thread-local increment; direct malloc calls are not seen.
#include <cstdint>

namespace talus {

uint64_t thread_heap_allocations();

}  // namespace talus
