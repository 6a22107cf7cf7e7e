#include "talus/dashboard/frame_queue.hpp"

#include <iterator>
#include <stdexcept>

namespace talus::dashboard {

namespace {
std::size_t size_of(const Frame& f) { return f.data ? f.data->size() : 0; }
}  // namespace

FrameQueue::FrameQueue(std::size_t max_frames, std::size_t max_bytes) : max_frames_(max_frames), max_bytes_(max_bytes) {
  if (max_frames == 0 || max_bytes == 0) throw std::invalid_argument("FrameQueue: capacity must be > 0");
}

bool FrameQueue::drop_oldest_droppable() {
  for (auto it = q_.begin(); it != q_.end(); ++it) {
    if (it->kind == FrameKind::Droppable) {
      bytes_ -= size_of(*it);
      q_.erase(it);
      ++dropped_;
      return true;
    }
  }
  return false;
}

FrameQueue::Push FrameQueue::push(Frame f) {
  const std::size_t n = size_of(f);
  if (f.kind == FrameKind::Keyed) {
    for (auto& q : q_) {
      if (q.kind == FrameKind::Keyed && q.key == f.key) {
        if (bytes_ - size_of(q) + n > max_bytes_) break;  // too big to swap in: treat as new
        bytes_ = bytes_ - size_of(q) + n;
        q = std::move(f);
        ++replaced_;
        return Push::Replaced;
      }
    }
  }
  if (n > max_bytes_) {
    if (f.kind == FrameKind::Droppable) {
      ++dropped_;
      return Push::DroppedNew;
    }
    return Push::Overflow;
  }
  bool dropped_one = false;
  while (!fits(n)) {
    if (!drop_oldest_droppable()) {
      if (f.kind == FrameKind::Droppable) {
        ++dropped_;
        return Push::DroppedNew;
      }
      return Push::Overflow;
    }
    dropped_one = true;
  }
  bytes_ += n;
  if (f.kind == FrameKind::Droppable) {
    q_.push_back(std::move(f));
  } else {
    // Acknowledgements, events and status go ahead of queued plot frames (in their own order):
    // an E-STOP's answer never waits behind pictures.
    auto it = q_.end();
    while (it != q_.begin() && std::prev(it)->kind == FrameKind::Droppable) --it;
    q_.insert(it, std::move(f));
  }
  return dropped_one ? Push::DroppedOldest : Push::Queued;
}

Frame FrameQueue::pop() {
  if (q_.empty()) throw std::logic_error("FrameQueue::pop on an empty queue");
  Frame f = std::move(q_.front());
  q_.pop_front();
  bytes_ -= size_of(f);
  return f;
}

}  // namespace talus::dashboard
