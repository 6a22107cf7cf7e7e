#pragma once
// SELECT_LAW takes effect only once the supervisor has accepted it (it logs the request and checks
// its origin and the state first: "log, decide, commit"), never on the request alone. Requests
// and the supervisor's answers travel on two topics and may arrive in either order, so both are
// held until they meet (same request_id and origin) or expire. Pure: times come in; fixed
// capacity, no allocation.
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "talus/contracts.hpp"

namespace talus::controller {

class LawRequests {
 public:
  static constexpr std::size_t kCapacity = 8;        // held requests and held answers, each
  static constexpr int64_t kHoldNs = 5'000'000'000;  // beyond the supervisor's answer time, even loaded
  static constexpr std::size_t kOriginChars = 64;    // OperatorRequest.origin is string<64>

  // A SELECT_LAW request for this controller's device.
  std::optional<msg::ControlLaw> on_request(uint64_t request_id, std::string_view origin, msg::ControlLaw law,
                                            int64_t now_ns);
  // The sole supervisor's answer to a SELECT_LAW request (other commands are ignored).
  std::optional<msg::ControlLaw> on_response(uint64_t request_id, std::string_view origin, bool accepted,
                                             int64_t now_ns);
  std::size_t held_requests() const;
  std::size_t held_answers() const;

 private:
  struct Key {
    uint64_t id = 0;
    std::array<char, kOriginChars + 1> origin{};
    uint8_t origin_len = 0;
    bool matches(uint64_t i, std::string_view o) const;
    void set(uint64_t i, std::string_view o);
  };
  struct Held {
    bool used = false;
    Key key;
    int64_t at_ns = 0;
    msg::ControlLaw law = msg::LAW_ADAPTIVE_BACKSTEPPING;  // requests only
    bool accepted = false;                                 // answers only
  };
  void expire(int64_t now_ns);
  static Held& slot(std::array<Held, kCapacity>& a);  // a free one, else the oldest
  std::array<Held, kCapacity> requests_{}, answers_{};
};

}  // namespace talus::controller
