#pragma once
// One realtime policy for the processes on the 1 kHz path (bridge, controller, supervisor),
// from each one's `realtime:` section:
//   sched_fifo: auto | true | false   auto (shipped): SCHED_FIFO where this user may (root,
//                                     CAP_SYS_NICE or RLIMIT_RTPRIO), one note where not;
//                                     true: a warning where not; false: normal scheduling
//   priority: N                       the process's loop / verdict thread
//   middleware_priority: N            Fast DDS's own threads (receive, events, heartbeats)
//   cpu: N | -1                       pin the loop thread; lock_memory: mlockall
// Fast DDS 2.9 has no thread settings: its threads inherit the policy of the thread that creates
// the participant. So the order is deliberate: prepare_middleware_threads() before the
// participant (its threads get middleware_priority, below the loop's, above every normal
// process, so a CPU hog cannot starve the delivery of samples and commands), then
// apply_loop_realtime() on the loop thread. TALUS_REALTIME=off|auto|on overrides sched_fifo
// (the tests run many systems on two cores: off there).
#include "talus/config.hpp"

namespace talus {

struct RealtimeSettings {
  enum class Fifo { Off, Auto, On };
  Fifo sched_fifo = Fifo::Off;
  int priority = 80;             // 1..99
  int middleware_priority = 70;  // 1..99, below priority
  int cpu = -1;                  // pin the loop thread to this CPU, -1 = no affinity
  bool lock_memory = false;      // mlockall(MCL_CURRENT | MCL_FUTURE)
  bool enabled() const { return sched_fifo != Fifo::Off; }
};

// The `realtime:` section (absent: off). Errors name file:line:key.
RealtimeSettings read_realtime(const std::optional<config::ConfigNode>& section, int default_priority);

// What was applied, for the logs, the heartbeat and the bench.
struct RealtimeOutcome {
  bool fifo = false;      // SCHED_FIFO in force on the thread
  bool permitted = true;  // false: the kernel refused (EPERM)
  bool complete = true;   // everything asked was applied
};

// On the thread that will create the DDS participant, before it does.
RealtimeOutcome prepare_middleware_threads(const RealtimeSettings& s);
// On the loop thread, after the participant exists: its priority, pinning and locked memory.
RealtimeOutcome apply_loop_realtime(const RealtimeSettings& s);

}  // namespace talus
