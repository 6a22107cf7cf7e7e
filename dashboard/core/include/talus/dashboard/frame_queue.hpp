#pragma once
// What waits to be written to one WebSocket client. Fixed capacity in frames and bytes, so a
// client that stops reading costs a bounded amount of memory:
//   - Droppable frames (plot columns, Foxglove samples) make room by dropping the oldest
//     droppable frame; the drops are counted and the client is told.
//   - Keyed frames (the newest safety status, the health table) replace a queued frame with the
//     same key: only the newest one matters.
//   - Other frames (acknowledgements, events) are never dropped: when they do not fit, push()
//     says Overflow and the caller closes that client (it can reconnect and get the state anew).
//   - Keyed and other frames go ahead of the queued droppable ones (in their own order).
// Pure (no sockets, no locks): one per client, used from the server's I/O thread.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>

namespace talus::dashboard {

enum class FrameKind { Droppable, Keyed, Control };

struct Frame {
  FrameKind kind = FrameKind::Control;
  std::string key;                          // for Keyed
  std::shared_ptr<const std::string> data;  // shared by every client it is sent to
  bool binary = false;
};

class FrameQueue {
 public:
  enum class Push { Queued, Replaced, DroppedOldest, DroppedNew, Overflow };

  FrameQueue(std::size_t max_frames, std::size_t max_bytes);

  Push push(Frame f);
  bool empty() const { return q_.empty(); }
  std::size_t size() const { return q_.size(); }
  std::size_t bytes() const { return bytes_; }
  // Removes and returns the oldest frame (queue must not be empty).
  Frame pop();

  uint64_t dropped() const { return dropped_; }
  uint64_t replaced() const { return replaced_; }

 private:
  bool fits(std::size_t add) const { return q_.size() < max_frames_ && bytes_ + add <= max_bytes_; }
  bool drop_oldest_droppable();
  std::size_t max_frames_, max_bytes_;
  std::deque<Frame> q_;
  std::size_t bytes_ = 0;
  uint64_t dropped_ = 0, replaced_ = 0;
};

}  // namespace talus::dashboard
