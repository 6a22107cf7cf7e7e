#pragma once
// Who wrote a sample: the RTPS writer GUID (12-byte participant prefix + 4-byte entity id),
// and the set of writers currently matched to a reader. Pure data, no DDS, so the safety
// layers that decide whom to believe (OutputGate, the controller, the supervisor) are tested
// without processes.
//
// Without DDS Security anyone on the domain may write any topic. A safety-relevant topic
// has exactly one rightful writer (one supervisor, one controller per device): while a second
// writer is matched, nobody can tell which one speaks for the system, so the consumers treat
// that as a conflict and a sample from anyone but the sole matched writer as foreign.
#include <array>
#include <cstdint>
#include <cstring>

namespace talus {

struct WriterId {
  std::array<uint8_t, 16> bytes{};

  bool operator==(const WriterId& o) const { return std::memcmp(bytes.data(), o.bytes.data(), 16) == 0; }
  bool operator!=(const WriterId& o) const { return !(*this == o); }
  // Writers of one participant (one process) share the first 12 bytes.
  bool same_participant(const WriterId& o) const { return std::memcmp(bytes.data(), o.bytes.data(), 12) == 0; }
};

// Writers matched to one reader, fixed capacity. `count` is exact even past capacity.
struct MatchedWriters {
  static constexpr int kCapacity = 8;
  int32_t count = 0;
  std::array<WriterId, kCapacity> ids{};

  bool contains(const WriterId& w) const {
    for (int i = 0; i < count && i < kCapacity; ++i) {
      if (ids[static_cast<std::size_t>(i)] == w) return true;
    }
    return false;
  }
  void add(const WriterId& w) {
    if (contains(w)) return;
    if (count < kCapacity) ids[static_cast<std::size_t>(count)] = w;
    ++count;
  }
  void remove(const WriterId& w) {
    const int n = count < kCapacity ? count : kCapacity;
    for (int i = 0; i < n; ++i) {
      if (ids[static_cast<std::size_t>(i)] != w) continue;
      ids[static_cast<std::size_t>(i)] = ids[static_cast<std::size_t>(n - 1)];
      --count;
      return;
    }
    if (count > kCapacity) --count;  // one of those past capacity left
  }
  // Matched writers that belong to another participant than `own` (a process's own writer
  // matches its own reader).
  int32_t others_than(const WriterId& own) const {
    int32_t n = count;
    for (int i = 0; i < count && i < kCapacity; ++i) n -= ids[static_cast<std::size_t>(i)].same_participant(own);
    return n;
  }
};

// Where a sample comes from, judged against the reader's matched writers.
enum class SampleSource {
  Sole,      // the one matched writer: believe it
  Foreign,   // not the sole matched writer (a writer that has just left, or an unknown one)
  Conflict,  // more than one writer is matched: no sample on this topic can be believed
};

inline SampleSource classify_source(const WriterId& writer, const MatchedWriters& matched) {
  if (matched.count > 1) return SampleSource::Conflict;
  if (matched.count == 1 && matched.ids[0] == writer) return SampleSource::Sole;
  return SampleSource::Foreign;
}

}  // namespace talus
