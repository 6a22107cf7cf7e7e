#include "talus/heartbeat.hpp"

#include <unistd.h>

#include "talus/clock.hpp"
#include "talus/process.hpp"

namespace talus {

HeartbeatBuilder::HeartbeatBuilder(msg::ProcessRole role, const std::string& instance) {
  // FixedString cuts longer text at its bound (idl/Heartbeat.idl).
  hb_.role(role);
  hb_.instance(instance);
  hb_.pid(static_cast<uint32_t>(getpid()));
  hb_.host(hostname());
}

msg::Heartbeat& HeartbeatBuilder::next(bool healthy, const std::string& status_text, uint64_t cycles,
                                       const LoopStats* loop, const LatencyHistogram* latency, int64_t loop_period_ns) {
  hb_.counter(++counter_);
  hb_.publish_time_ns(realtime_ns());
  hb_.healthy(healthy);
  hb_.status_text(status_text);
  auto& l = hb_.loop();
  l.period_ns(loop_period_ns);
  l.cycles(cycles);
  if (loop) {
    l.overruns(loop->overruns);
    l.jitter_p50_ns(loop->jitter.percentile(50));
    l.jitter_p99_ns(loop->jitter.percentile(99));
    l.jitter_max_ns(loop->jitter.max());
  }
  if (latency) {
    l.latency_p50_ns(latency->percentile(50));
    l.latency_p99_ns(latency->percentile(99));
    l.latency_max_ns(latency->max());
  }
  return hb_;
}

HeartbeatPublisher::HeartbeatPublisher(bus::Participant& p, msg::ProcessRole role, const std::string& instance,
                                       int64_t period_ns)
    : writer_(p.writer(topics::heartbeat())), builder_(role, instance), period_ns_(period_ns) {}

bool HeartbeatPublisher::due() const { return monotonic_ns() - last_ns_ >= period_ns_; }

void HeartbeatPublisher::tick(bool healthy, const std::string& status_text, uint64_t cycles, const LoopStats* loop,
                              const LatencyHistogram* latency, int64_t loop_period_ns) {
  const int64_t now = monotonic_ns();
  if (now - last_ns_ < period_ns_) return;
  last_ns_ = now;
  writer_->write(builder_.next(healthy, status_text, cycles, loop, latency, loop_period_ns));
}

}  // namespace talus
