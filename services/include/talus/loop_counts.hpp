#pragma once
// One bridge's loop as its SensorSamples show it: ticks per second (from the bridge's own
// publish stamps, so the reader's polling does not matter), missed deadlines, samples missing
// by sequence and answers applied late. Shared by talus-launch (status line, summary, health)
// and talus-record (trial_end metadata), so both report the same numbers.
#include <cstdint>

#include "talus/msg.hpp"

namespace talus {

// Counts a bridge's loop from its SensorSamples (sequence numbers, source stamps, counters).
// A restarted bridge (its sequence starts over) continues the totals.
class LoopCounts {
 public:
  void on_sample(uint64_t sequence, int64_t publish_time_ns, const msg::BridgeCounters& c);

  bool any() const { return have_; }
  uint64_t ticks() const;  // samples published by the bridge since the first one seen
  uint64_t missing() const { return done_.missing + cur_missing_; }  // by sequence: published, never seen
  uint64_t missed_deadlines() const;                                 // the bridge's loop woke a period or more late
  uint64_t answers_late() const;                                     // ticks whose own answer had not arrived in time
  double ticks_per_s() const;                                        // over the whole run, from the bridge's own stamps
  double fraction(uint64_t n) const { return ticks() ? static_cast<double>(n) / static_cast<double>(ticks()) : 0.0; }

  // Rate since the previous call (the status line's window); 0 if no new sample.
  double window_ticks_per_s();

 private:
  struct Totals {
    uint64_t ticks = 0, intervals = 0, missing = 0, deadlines = 0, late = 0;
    double seconds = 0.0;
  };
  bool have_ = false;
  Totals done_;  // earlier runs of the bridge (before a restart)
  uint64_t first_seq_ = 0, last_seq_ = 0, cur_missing_ = 0;
  int64_t first_ns_ = 0, last_ns_ = 0;
  msg::BridgeCounters first_c_, last_c_;
  uint64_t win_seq_ = 0;
  int64_t win_ns_ = 0;
};

}  // namespace talus
