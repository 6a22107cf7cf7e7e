#include "law_requests.hpp"

#include <algorithm>
#include <cstring>

namespace talus::controller {

bool LawRequests::Key::matches(uint64_t i, std::string_view o) const {
  return id == i && o.size() == origin_len && std::memcmp(origin.data(), o.data(), origin_len) == 0;
}

void LawRequests::Key::set(uint64_t i, std::string_view o) {
  id = i;
  origin_len = static_cast<uint8_t>(std::min(o.size(), kOriginChars));
  std::memcpy(origin.data(), o.data(), origin_len);
}

LawRequests::Held& LawRequests::slot(std::array<Held, kCapacity>& a) {
  auto free = std::find_if(a.begin(), a.end(), [](const Held& h) { return !h.used; });
  if (free != a.end()) return *free;
  return *std::min_element(a.begin(), a.end(), [](const Held& x, const Held& y) { return x.at_ns < y.at_ns; });
}

void LawRequests::expire(int64_t now_ns) {
  for (auto* a : {&requests_, &answers_}) {
    for (auto& h : *a) {
      if (h.used && now_ns - h.at_ns > kHoldNs) h.used = false;
    }
  }
}

std::optional<msg::ControlLaw> LawRequests::on_request(uint64_t request_id, std::string_view origin,
                                                       msg::ControlLaw law, int64_t now_ns) {
  expire(now_ns);
  if (origin.size() > kOriginChars) return std::nullopt;  // not a request the contract can carry
  for (auto& a : answers_) {
    if (a.used && a.key.matches(request_id, origin)) {
      a.used = false;  // the answer came first
      if (a.accepted) return law;
      return std::nullopt;
    }
  }
  for (const auto& r : requests_) {
    if (r.used && r.key.matches(request_id, origin)) return std::nullopt;  // a repeat of a held request
  }
  Held& h = slot(requests_);
  h = Held{true, {}, now_ns, law, false};
  h.key.set(request_id, origin);
  return std::nullopt;
}

std::optional<msg::ControlLaw> LawRequests::on_response(uint64_t request_id, std::string_view origin, bool accepted,
                                                        int64_t now_ns) {
  expire(now_ns);
  if (origin.size() > kOriginChars) return std::nullopt;
  for (auto& r : requests_) {
    if (r.used && r.key.matches(request_id, origin)) {
      r.used = false;
      if (accepted) return r.law;
      return std::nullopt;
    }
  }
  for (const auto& a : answers_) {
    if (a.used && a.key.matches(request_id, origin)) return std::nullopt;  // the same answer again
  }
  Held& h = slot(answers_);
  h = Held{true, {}, now_ns, msg::LAW_ADAPTIVE_BACKSTEPPING, accepted};
  h.key.set(request_id, origin);
  return std::nullopt;
}

std::size_t LawRequests::held_requests() const {
  return static_cast<std::size_t>(
      std::count_if(requests_.begin(), requests_.end(), [](const Held& h) { return h.used; }));
}

std::size_t LawRequests::held_answers() const {
  return static_cast<std::size_t>(
      std::count_if(answers_.begin(), answers_.end(), [](const Held& h) { return h.used; }));
}

}  // namespace talus::controller
