#pragma once
// This process's Heartbeat: role, instance, pid, host, counter, health and loop statistics.
//
// HeartbeatBuilder fills the message the same way for every process (strings cut at the IDL
// bounds of idl/Heartbeat.idl: instance 32, host 64, status_text 128 characters; the counter
// counts from 1; stamped with CLOCK_REALTIME). HeartbeatPublisher sends it at 10 Hz over a typed
// writer; processes on raw (recording) participants (recorder, dashboard) serialize what the
// builder made and write it themselves.
#include <memory>
#include <string>

#include "talus/bus.hpp"
#include "talus/histogram.hpp"
#include "talus/loop.hpp"

namespace talus {

class HeartbeatBuilder {
 public:
  HeartbeatBuilder(msg::ProcessRole role, const std::string& instance);

  // The next heartbeat (counter + 1, stamped now). `loop` may be null (event-driven processes);
  // `cycles` counts the work items; `latency` holds the process-specific latency (may be null).
  // The message is reused: valid until the next call, and the caller may set further fields.
  msg::Heartbeat& next(bool healthy, const std::string& status_text, uint64_t cycles, const LoopStats* loop,
                       const LatencyHistogram* latency, int64_t loop_period_ns = 0);
  uint64_t count() const { return counter_; }

 private:
  msg::Heartbeat hb_;
  uint64_t counter_ = 0;
};

class HeartbeatPublisher {
 public:
  HeartbeatPublisher(bus::Participant& p, msg::ProcessRole role, const std::string& instance,
                     int64_t period_ns = 100'000'000);

  // True when a period has passed since the last one (lets callers skip building the text).
  bool due() const;
  // Publishes if a period has passed (see HeartbeatBuilder::next for the arguments).
  void tick(bool healthy, const std::string& status_text, uint64_t cycles, const LoopStats* loop,
            const LatencyHistogram* latency, int64_t loop_period_ns = 0);

 private:
  std::unique_ptr<bus::Writer<msg::Heartbeat>> writer_;
  HeartbeatBuilder builder_;
  int64_t period_ns_, last_ns_ = 0;
};

}  // namespace talus
