#pragma once
// Periodic loop on absolute deadlines (clock_nanosleep, CLOCK_MONOTONIC, TIMER_ABSTIME):
// a late cycle does not shift the schedule. A wake-up a whole period or more late is an
// overrun (a missed deadline, counted). The cycles it missed are then run back to back, up to
// `max_catch_up` periods behind, so the loop still does exactly one cycle per period (the
// simulated orthosis keeps wall-clock time, a trial has rate x duration samples); a loop
// further behind skips to the next deadline instead and counts what it dropped. Timing
// bookkeeping (DeadlineSchedule) is pure and testable with a fake clock; PeriodicLoop adds
// the sleeping.
#include <cstdint>
#include <functional>

#include "talus/histogram.hpp"

namespace talus {

struct LoopStats {
  uint64_t cycles = 0;
  uint64_t overruns = 0;         // cycles whose wake-up was a full period or more late (missed deadlines)
  uint64_t skipped_periods = 0;  // deadlines dropped because the loop was too far behind to catch up
  LatencyHistogram jitter;       // |wake-up - deadline| [ns]
};

class DeadlineSchedule {
 public:
  // max_catch_up: how many periods behind the loop may fall and still run every cycle (0: never
  // catch up, skip every deadline already past).
  DeadlineSchedule(int64_t period_ns, int64_t start_ns, int64_t max_catch_up = 0);
  int64_t period_ns() const { return period_ns_; }
  int64_t next_deadline() const { return deadline_; }
  // Called when the loop wakes at `now_ns` for next_deadline(). Records jitter, detects an
  // overrun (now - deadline >= period) and advances the deadline past `now_ns`.
  void on_wake(int64_t now_ns);
  const LoopStats& stats() const { return stats_; }
  LoopStats& stats() { return stats_; }

 private:
  int64_t period_ns_;
  int64_t deadline_;
  int64_t max_catch_up_;
  LoopStats stats_;
};

class PeriodicLoop {
 public:
  explicit PeriodicLoop(int64_t period_ns, int64_t max_catch_up = 0);
  // Runs `body` once per period until it returns false or `keep_running()` is false.
  void run(const std::function<bool()>& body, const std::function<bool()>& keep_running);
  const LoopStats& stats() const { return schedule_.stats(); }
  // Starts the statistics afresh (after a warm-up); the schedule goes on unchanged.
  void reset_stats() { schedule_.stats() = LoopStats{}; }
  int64_t period_ns() const { return schedule_.period_ns(); }

 private:
  DeadlineSchedule schedule_;
};

}  // namespace talus
