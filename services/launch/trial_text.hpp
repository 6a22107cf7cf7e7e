#pragma once
// Small text helpers shared by the launcher's demo and deployment modes.
#include <cstdio>
#include <ctime>
#include <string>

namespace talus::launch {

// Local time as the trial folders name it: 20261217-134948.
inline std::string trial_timestamp() {
  char buf[32];
  const std::time_t t = std::time(nullptr);
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&t));
  return buf;
}

// One number through a printf format ("%.1f").
inline std::string format_number(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

}  // namespace talus::launch
