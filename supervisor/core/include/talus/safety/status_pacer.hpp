#pragma once
// When the verdict on one SensorSample is published at once. The supervisor publishes a
// SafetyStatus on every tick (tick_hz, 200 Hz) in any case; between ticks a sample's verdict
// goes out only if it changes what a reader acts on (state, pre-arm verdict, which trips are
// active or latched), or if a bridge waits for a verdict on each sample (lockstep, or a
// bridge whose loop is not known yet). A trip is a transition, so it still leaves on the
// sample that showed it; what is no longer sent is ~800 identical "still ARMED" statuses a
// second to five readers (issue 14: each one wakes a thread in every reader).
// Pure: no DDS, no clock, no allocation.
#include <array>
#include <cstdint>

#include "talus/safety/supervisor.hpp"

namespace talus::safety {

// What a consumer of SafetyStatus acts on; times, values and texts left out.
struct StatusDigest {
  msg::SafetyState state = msg::SAFETY_STATE_BOOT;
  bool prearm_ok = false;
  uint8_t active_count = 0, latched_count = 0;
  std::array<uint32_t, 16> active{}, latched{};  // (reason << 1) | device index, as published
};
bool operator==(const StatusDigest& a, const StatusDigest& b);
inline bool operator!=(const StatusDigest& a, const StatusDigest& b) { return !(a == b); }

StatusDigest digest_of(const Supervisor& s);

class StatusPacer {
 public:
  // After evaluating a sample: true if its verdict must be published now. Counted either way.
  bool sample_verdict_due(const StatusDigest& now, bool bridge_waits_per_sample) {
    const bool due = bridge_waits_per_sample || !have_ || now != last_;
    ++(due ? at_once_ : deferred_);
    return due;
  }
  // Every status published (tick, sample, transition, request): what the readers now have.
  void published(const StatusDigest& d) {
    last_ = d;
    have_ = true;
  }
  uint64_t sample_verdicts_at_once() const { return at_once_; }
  uint64_t sample_verdicts_deferred() const { return deferred_; }  // left to the next tick

 private:
  StatusDigest last_{};
  bool have_ = false;
  uint64_t at_once_ = 0, deferred_ = 0;
};

}  // namespace talus::safety
