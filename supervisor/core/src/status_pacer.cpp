#include "talus/safety/status_pacer.hpp"

namespace talus::safety {
namespace {

template <std::size_t N>
uint8_t digest_trips(const TripList<N>& list, std::array<uint32_t, 16>& out) {
  std::size_t n = 0;
  for (; n < list.size() && n < out.size(); ++n) {  // SafetyStatus carries the first 16
    out[n] = (static_cast<uint32_t>(list[n].reason) << 1) | static_cast<uint32_t>(device_index(list[n].device_id));
  }
  return static_cast<uint8_t>(n);
}

}  // namespace

bool operator==(const StatusDigest& a, const StatusDigest& b) {
  if (a.state != b.state || a.prearm_ok != b.prearm_ok || a.active_count != b.active_count ||
      a.latched_count != b.latched_count)
    return false;
  for (std::size_t i = 0; i < a.active_count; ++i)
    if (a.active[i] != b.active[i]) return false;
  for (std::size_t i = 0; i < a.latched_count; ++i)
    if (a.latched[i] != b.latched[i]) return false;
  return true;
}

StatusDigest digest_of(const Supervisor& s) {
  StatusDigest d;
  d.state = s.state();
  d.prearm_ok = s.prearm().ok;
  d.active_count = digest_trips(s.conditions(), d.active);
  d.latched_count = digest_trips(s.machine().latched, d.latched);
  return d;
}

}  // namespace talus::safety
