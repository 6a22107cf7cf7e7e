#pragma once
// Puts one writer's samples back in sequence order before they are written.
//
// A recorder that joins a reliable, transient-local writer gets the writer's history as RTPS
// repairs while live samples already flow, so Fast DDS hands it 3 ... 10 first and 1, 2 after
// (seen on controller_state in a demo recording). MCAP readers expect each channel's sequence
// to increase. So a new writer's first samples are held for `hold_ns` and released sorted;
// afterwards a sample is released as soon as it continues the sequence, and one that leaves a
// hole is held until the hole fills or it has waited `hold_ns` (a sample that never comes: the
// recorder counts the gap elsewhere). A sample older than one already released is released at
// once and counted as late: nothing is ever dropped here.
//
// Pure: time is passed in; capacity is bounded (the oldest held sample is released first).
#include <cstddef>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

namespace talus::record {

template <typename Payload>
class WriterReorder {
 public:
  struct Item {
    uint64_t sequence;
    int64_t arrived_ns;
    Payload payload;
  };

  WriterReorder(int64_t hold_ns, std::size_t capacity) : hold_ns_(hold_ns), capacity_(capacity) {}

  // A sample arrived at `now_ns`; everything that may be written now is appended to `out`, in order.
  void push(uint64_t sequence, int64_t now_ns, Payload&& p, std::vector<Item>& out) {
    if (!seen_any_) {
      seen_any_ = true;
      first_ns_ = now_ns;
    }
    if (started_ && sequence < next_) {
      ++late_;
      out.push_back(Item{sequence, now_ns, std::move(p)});
      return;
    }
    if (started_ && sequence == next_ && held_.empty()) {
      ++next_;
      out.push_back(Item{sequence, now_ns, std::move(p)});
      return;
    }
    held_.emplace(sequence, Item{sequence, now_ns, std::move(p)});
    release(now_ns, out);
  }

  // Releases what has waited long enough (call regularly, e.g. every loop iteration).
  void poll(int64_t now_ns, std::vector<Item>& out) { release(now_ns, out); }

  // Everything still held, in order (end of the recording).
  void flush(std::vector<Item>& out) {
    while (!held_.empty()) pop_front(out);
    started_ = seen_any_;
  }

  uint64_t late() const { return late_; }
  std::size_t held() const { return held_.size(); }

 private:
  void release(int64_t now_ns, std::vector<Item>& out) {
    if (!started_) {
      if (now_ns - first_ns_ < hold_ns_ && held_.size() < capacity_) return;
      started_ = true;
      next_ = held_.begin()->first;
    }
    for (;;) {
      if (held_.empty()) return;
      const auto& first = held_.begin()->second;
      const bool continues = first.sequence == next_;
      const bool waited = now_ns - first.arrived_ns >= hold_ns_;
      if (!(continues || waited || held_.size() > capacity_)) return;
      pop_front(out);
    }
  }

  void pop_front(std::vector<Item>& out) {
    auto it = held_.begin();
    next_ = it->first + 1;
    out.push_back(std::move(it->second));
    held_.erase(it);
  }

  int64_t hold_ns_;
  std::size_t capacity_;
  bool seen_any_ = false, started_ = false;
  int64_t first_ns_ = 0;
  uint64_t next_ = 0;
  uint64_t late_ = 0;
  std::map<uint64_t, Item> held_;
};

}  // namespace talus::record
