#pragma once
// Loop health per process from its Heartbeats (talus/heartbeat, 10 Hz): age of the newest
// heartbeat, heartbeat and tick rates, latency percentiles, overruns (the recorder reports its
// dropped samples there). A process whose newest heartbeat is older than `stale_ns` is not
// alive (the page shows it red); one silent for `forget_ns` is removed. The sender's clock
// offset: the smallest (receive CLOCK_REALTIME - Heartbeat.publish_time_ns) over each rate
// window, i.e. the other host's clock behind ours plus the shortest network delay (well under
// a millisecond on a lab LAN); a process on another machine whose clock is off by more than a
// bound is flagged instead of silently skewing recordings (docs/deployment.md, Clocks). Pure:
// times passed in (local CLOCK_MONOTONIC and CLOCK_REALTIME of reception), fixed capacity.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace talus::dashboard {

struct HeartbeatInfo {
  std::string role;  // bridge | controller | supervisor | recorder | dashboard | tool
  std::string instance;
  std::string host;
  uint32_t pid = 0;
  uint64_t counter = 0;
  bool healthy = true;
  std::string status_text;
  int64_t period_ns = 0;
  uint64_t cycles = 0;
  uint64_t overruns = 0;
  int64_t latency_p50_ns = 0, latency_p99_ns = 0, latency_max_ns = 0;
  int64_t jitter_p99_ns = 0;
  int64_t publish_time_ns = 0;  // the sender's CLOCK_REALTIME stamp
};

struct HealthRow {
  HeartbeatInfo last;
  int64_t age_ns = 0;
  bool alive = false;
  double heartbeat_hz = 0;         // heartbeats per second over the last rate window
  double tick_hz = 0;              // loop cycles per second over the same window
  uint64_t missed_heartbeats = 0;  // counter gaps
  bool clock_offset_known = false;
  int64_t clock_offset_ns = 0;  // our clock minus the sender's (+ the shortest delay), see above
};

class HealthTable {
 public:
  HealthTable(std::size_t capacity, int64_t stale_ns, int64_t forget_ns);
  // `rx_real_ns`: our CLOCK_REALTIME at reception (0: unknown, no clock offset).
  void update(const HeartbeatInfo& hb, int64_t now_ns, int64_t rx_real_ns = 0);
  std::vector<HealthRow> rows(int64_t now_ns);
  int64_t stale_ns() const { return stale_ns_; }

 private:
  struct Entry {
    HealthRow row;
    int64_t last_rx_ns = 0;
    int64_t rate_t0_ns = 0;
    uint64_t rate_counter0 = 0, rate_cycles0 = 0;
    int64_t window_min_offset_ns = 0;
    bool window_has_offset = false;
  };
  std::size_t capacity_;
  int64_t stale_ns_, forget_ns_;
  std::vector<Entry> entries_;
};

}  // namespace talus::dashboard
