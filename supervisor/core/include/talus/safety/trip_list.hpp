#pragma once
// One violated condition (the core's plain twin of Trip: the generated message type
// registers its type object in every default constructor, which locks and allocates, so the
// core never constructs one) and a bounded list of them (no allocation).
#include <array>
#include <cstddef>
#include <cstdint>

#include "talus/msg/SafetyStatus.hpp"

namespace talus::safety {

struct Trip {
  msg::TripReason reason = msg::TRIP_NONE;
  msg::DeviceId device_id = msg::DEVICE_LEFT;
  double value = 0.0;  // offending value, SI unit of the limit
  double limit = 0.0;
  int64_t time_ns = 0;  // CLOCK_REALTIME when detected
  uint64_t sample_sequence_number = 0;
  std::array<char, 97> detail{};  // SafetyStatus carries 96 characters
};

// Builds a Trip; `detail` is printf-formatted into its 96-character field.
Trip make_trip(msg::TripReason reason, msg::DeviceId device, double value, double limit, int64_t time_ns,
               uint64_t sample_sequence_number, const char* fmt, ...) __attribute__((format(printf, 7, 8)));

template <std::size_t N>
class TripList {
 public:
  static constexpr std::size_t kCapacity = N;
  void clear() {
    size_ = 0;
    overflow_ = 0;
  }
  // Adds `t` unless full (then counted in overflow()). Returns false if it was dropped.
  bool add(const Trip& t) {
    if (size_ == N) {
      ++overflow_;
      return false;
    }
    items_[size_++] = t;
    return true;
  }
  const Trip* find(msg::TripReason r, msg::DeviceId d) const {
    for (std::size_t i = 0; i < size_; ++i) {
      if (items_[i].reason == r && items_[i].device_id == d) return &items_[i];
    }
    return nullptr;
  }
  const Trip* find(msg::TripReason r) const {
    for (std::size_t i = 0; i < size_; ++i) {
      if (items_[i].reason == r) return &items_[i];
    }
    return nullptr;
  }
  bool contains(msg::TripReason r, msg::DeviceId d) const { return find(r, d) != nullptr; }
  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  std::size_t overflow() const { return overflow_; }
  const Trip& operator[](std::size_t i) const { return items_[i]; }
  Trip& operator[](std::size_t i) { return items_[i]; }
  const Trip* begin() const { return items_.data(); }
  const Trip* end() const { return items_.data() + size_; }

 private:
  std::array<Trip, N> items_{};
  std::size_t size_ = 0;
  std::size_t overflow_ = 0;
};

// Conditions evaluated in one pass (more than the 16 a SafetyStatus carries: the status shows
// the highest-ranked 16).
using ConditionList = TripList<32>;
// Latched causes, as many as SafetyStatus.latched_trips carries.
using LatchedList = TripList<16>;

}  // namespace talus::safety
