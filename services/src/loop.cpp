#include "talus/loop.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "talus/clock.hpp"

namespace talus {

DeadlineSchedule::DeadlineSchedule(int64_t period_ns, int64_t start_ns, int64_t max_catch_up)
    : period_ns_(period_ns), deadline_(start_ns), max_catch_up_(max_catch_up) {
  if (period_ns <= 0) throw std::invalid_argument("loop period must be positive");
  if (max_catch_up < 0) throw std::invalid_argument("loop catch-up must not be negative");
}

void DeadlineSchedule::on_wake(int64_t now_ns) {
  const int64_t late = now_ns - deadline_;
  stats_.jitter.record(late < 0 ? -late : late);
  ++stats_.cycles;
  if (late >= period_ns_) {
    ++stats_.overruns;
    // Within reach, the missed cycles follow at once (their deadlines are past); beyond it,
    // every deadline already past is dropped.
    const int64_t missed = late / period_ns_;
    if (missed > max_catch_up_) {
      stats_.skipped_periods += static_cast<uint64_t>(missed);
      deadline_ += missed * period_ns_;
    }
  }
  deadline_ += period_ns_;
}

PeriodicLoop::PeriodicLoop(int64_t period_ns, int64_t max_catch_up)
    : schedule_(period_ns, monotonic_ns() + period_ns, max_catch_up) {}

void PeriodicLoop::run(const std::function<bool()>& body, const std::function<bool()>& keep_running) {
  while (keep_running()) {
    const timespec deadline = to_timespec(schedule_.next_deadline());
    int rc;
    do {
      rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr);
    } while (rc == EINTR && keep_running());
    if (!keep_running()) break;
    schedule_.on_wake(monotonic_ns());
    if (!body()) break;
  }
}

}  // namespace talus
