#pragma once
// Publishes this process's Heartbeat at 10 Hz: role, instance, pid, host, counter, health and
// loop statistics. Call tick() from the process's loop; it publishes when one is due.
#include <memory>
#include <string>

#include "talus/bus.hpp"
#include "talus/histogram.hpp"
#include "talus/loop.hpp"

namespace talus {

class HeartbeatPublisher {
 public:
  HeartbeatPublisher(bus::Participant& p, msg::ProcessRole role, std::string instance, int64_t period_ns = 100'000'000);

  // True when a period has passed since the last one (lets callers skip building the text).
  bool due() const;
  // Publishes if a period has passed. `loop` may be null (event-driven processes); `cycles`
  // counts the work items; `latency` holds the process-specific latency (may be null).
  void tick(bool healthy, const std::string& status_text, uint64_t cycles, const LoopStats* loop,
            const LatencyHistogram* latency, int64_t loop_period_ns = 0);

 private:
  std::unique_ptr<bus::Writer<msg::Heartbeat>> writer_;
  msg::ProcessRole role_;
  std::string instance_, host_;
  int64_t period_ns_, last_ns_ = 0;
  uint64_t counter_ = 0;
};

}  // namespace talus
