#pragma once
// At most `burst` log lines per `window_ns` from one source on a loop thread (e.g. the bridge's
// gate changes, which flap at the tick rate when commands come late): the rest are counted and
// the next line that is let through says how many were not logged. Pure: time is passed in,
// no allocation.
#include <cstdint>

namespace talus {

class LogThrottle {
 public:
  LogThrottle(int64_t window_ns, uint32_t burst) : window_ns_(window_ns), burst_(burst) {}

  // True if a line may be logged at `now_ns`; false counts it as suppressed.
  bool allow(int64_t now_ns) {
    if (now_ns - window_start_ns_ >= window_ns_ || !started_) {
      started_ = true;
      window_start_ns_ = now_ns;
      in_window_ = 0;
    }
    if (in_window_ < burst_) {
      ++in_window_;
      return true;
    }
    ++pending_;
    ++suppressed_total_;
    return false;
  }
  // Lines suppressed since the last allowed one was reported; resets the count.
  uint64_t take_suppressed() {
    const uint64_t n = pending_;
    pending_ = 0;
    return n;
  }
  uint64_t suppressed_total() const { return suppressed_total_; }

 private:
  int64_t window_ns_;
  uint32_t burst_;
  int64_t window_start_ns_ = 0;
  uint32_t in_window_ = 0;
  bool started_ = false;
  uint64_t pending_ = 0, suppressed_total_ = 0;
};

}  // namespace talus
