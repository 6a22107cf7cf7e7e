#include "talus/safety/trip_list.hpp"

#include <cstdarg>
#include <cstdio>

namespace talus::safety {

Trip make_trip(msg::TripReason reason, msg::DeviceId device, double value, double limit, int64_t time_ns,
               uint64_t sample_sequence_number, const char* fmt, ...) {
  Trip t;
  t.reason = reason;
  t.device_id = device;
  t.value = value;
  t.limit = limit;
  t.time_ns = time_ns;
  t.sample_sequence_number = sample_sequence_number;
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(t.detail.data(), t.detail.size(), fmt, ap);
  va_end(ap);
  return t;
}

}  // namespace talus::safety
