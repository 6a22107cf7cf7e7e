#include "talus/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>

#include <spdlog/spdlog.h>

namespace talus {
namespace {

using config::Range;

RealtimeSettings::Fifo fifo_from(const std::string& v) {
  if (v == "auto") return RealtimeSettings::Fifo::Auto;
  if (v == "true" || v == "on") return RealtimeSettings::Fifo::On;
  return RealtimeSettings::Fifo::Off;
}

// SCHED_FIFO at `priority` for the calling thread (0: SCHED_OTHER). One line when refused.
RealtimeOutcome set_policy(const RealtimeSettings& s, int priority, const char* which) {
  RealtimeOutcome out;
  if (!s.enabled()) return out;
  sched_param p{};
  p.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
  if (rc == 0) {
    out.fifo = true;
    return out;
  }
  out.permitted = rc != EPERM;
  out.complete = false;
  static bool told = false;  // once per process, not per thread
  if (told) return out;
  told = true;
  if (s.sched_fifo == RealtimeSettings::Fifo::Auto && rc == EPERM) {
    spdlog::info(
        "realtime: SCHED_FIFO not permitted for this user (needs root, CAP_SYS_NICE or RLIMIT_RTPRIO; "
        "docs/performance.md), normal scheduling");
  } else {
    spdlog::warn("realtime: SCHED_FIFO priority {} for the {} not applied ({}); normal scheduling", priority, which,
                 std::strerror(rc));
  }
  return out;
}

}  // namespace

RealtimeSettings read_realtime(const std::optional<config::ConfigNode>& section, int default_priority) {
  RealtimeSettings rt;
  rt.priority = default_priority;
  rt.middleware_priority = default_priority - 10;
  if (section) {
    const auto& n = *section;
    rt.sched_fifo = fifo_from(n.optional_choice("sched_fifo", "false", {"auto", "true", "false"}));
    rt.priority = n.optional<int>("priority", default_priority, Range<int>{2, 99});
    rt.middleware_priority = n.optional<int>("middleware_priority", rt.priority - 10, Range<int>{1, 99});
    if (rt.middleware_priority >= rt.priority) {
      n.fail("middleware_priority", "must be below priority (" + std::to_string(rt.priority) +
                                        "): the loop thread must not wait for the middleware's housekeeping");
    }
    rt.cpu = n.optional<int>("cpu", -1, Range<int>{-1, 1023});
    rt.lock_memory = n.optional<bool>("lock_memory", false);
  }
  if (const char* e = std::getenv("TALUS_REALTIME"); e && *e) rt.sched_fifo = fifo_from(e);
  return rt;
}

RealtimeOutcome prepare_middleware_threads(const RealtimeSettings& s) {
  return set_policy(s, s.middleware_priority, "DDS threads");
}

RealtimeOutcome apply_loop_realtime(const RealtimeSettings& s) {
  RealtimeOutcome out = set_policy(s, s.priority, "loop thread");
  if (s.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    spdlog::warn("realtime: mlockall failed ({}); running without locked memory", std::strerror(errno));
    out.complete = false;
  }
  if (s.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(s.cpu, &set);
    const int rc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    if (rc != 0) {
      spdlog::warn("realtime: cannot pin to CPU {} ({}); running unpinned", s.cpu, std::strerror(rc));
      out.complete = false;
    }
  }
  return out;
}

}  // namespace talus
