#include "talus/dashboard/health.hpp"

#include <algorithm>
#include <stdexcept>
#include <tuple>

namespace talus::dashboard {

HealthTable::HealthTable(std::size_t capacity, int64_t stale_ns, int64_t forget_ns)
    : capacity_(capacity), stale_ns_(stale_ns), forget_ns_(forget_ns) {
  if (capacity == 0) throw std::invalid_argument("HealthTable: capacity must be > 0");
  entries_.reserve(capacity);
}

void HealthTable::update(const HeartbeatInfo& hb, int64_t now_ns, int64_t rx_real_ns) {
  Entry* e = nullptr;
  for (auto& x : entries_) {
    const auto& l = x.row.last;
    if (l.role == hb.role && l.instance == hb.instance && l.host == hb.host && l.pid == hb.pid) e = &x;
  }
  if (!e) {
    if (entries_.size() == capacity_) {
      auto oldest = std::min_element(entries_.begin(), entries_.end(),
                                     [](const Entry& a, const Entry& b) { return a.last_rx_ns < b.last_rx_ns; });
      entries_.erase(oldest);
    }
    // A restarted process (new pid) replaces the row of its dead predecessor.
    entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                  [&](const Entry& x) {
                                    return x.row.last.role == hb.role && x.row.last.instance == hb.instance &&
                                           x.row.last.host == hb.host && now_ns - x.last_rx_ns > stale_ns_;
                                  }),
                   entries_.end());
    entries_.push_back({});
    e = &entries_.back();
    e->rate_t0_ns = now_ns;
    e->rate_counter0 = hb.counter;
    e->rate_cycles0 = hb.cycles;
  } else {
    if (hb.counter > e->row.last.counter + 1) e->row.missed_heartbeats += hb.counter - e->row.last.counter - 1;
    const int64_t dt = now_ns - e->rate_t0_ns;
    if (dt >= 1'000'000'000) {  // rates over >= 1 s windows
      const double s = static_cast<double>(dt) * 1e-9;
      e->row.heartbeat_hz = static_cast<double>(hb.counter - std::min(hb.counter, e->rate_counter0)) / s;
      e->row.tick_hz = static_cast<double>(hb.cycles - std::min(hb.cycles, e->rate_cycles0)) / s;
      e->rate_t0_ns = now_ns;
      e->rate_counter0 = hb.counter;
      e->rate_cycles0 = hb.cycles;
      if (e->window_has_offset) {
        e->row.clock_offset_ns = e->window_min_offset_ns;
        e->row.clock_offset_known = true;
        e->window_has_offset = false;
      }
    }
  }
  if (rx_real_ns > 0 && hb.publish_time_ns > 0) {
    const int64_t offset = rx_real_ns - hb.publish_time_ns;
    if (!e->window_has_offset || offset < e->window_min_offset_ns) e->window_min_offset_ns = offset;
    e->window_has_offset = true;
    if (!e->row.clock_offset_known) {  // a first estimate at once, refined every window
      e->row.clock_offset_ns = offset;
      e->row.clock_offset_known = true;
    }
  }
  e->row.last = hb;
  e->last_rx_ns = now_ns;
}

std::vector<HealthRow> HealthTable::rows(int64_t now_ns) {
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                [&](const Entry& e) { return now_ns - e.last_rx_ns > forget_ns_; }),
                 entries_.end());
  std::vector<HealthRow> out;
  out.reserve(entries_.size());
  for (auto& e : entries_) {
    HealthRow r = e.row;
    r.age_ns = now_ns - e.last_rx_ns;
    r.alive = r.age_ns <= stale_ns_;
    out.push_back(r);
  }
  std::sort(out.begin(), out.end(), [](const HealthRow& a, const HealthRow& b) {
    return std::tie(a.last.role, a.last.instance, a.last.host, a.last.pid) <
           std::tie(b.last.role, b.last.instance, b.last.host, b.last.pid);
  });
  return out;
}

}  // namespace talus::dashboard
