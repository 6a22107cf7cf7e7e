#pragma once
// A writer whose DDS writes happen on a thread of its own, not on the caller's. The 1 kHz loop
// hands each sample over through a fixed ring (talus/spsc_ring.hpp) and goes back to its loop;
// the writer thread wakes every `period` and writes what is queued, oldest first. For reliable
// telemetry such as ControllerState: Fast DDS 2.9's reliable write allocates on every call
// (its StatefulWriter walks the matched readers through std::function, ~10 operator new per
// write, docs/performance.md) and takes the writer's mutex, which its event thread also holds
// while it answers acknowledgements. Neither belongs on the thread that answers the sensor.
// Order and content are kept; a sample is late by at most `period` plus the write. A full ring
// (the writer thread starved for capacity × the loop period) refuses the sample: counted,
// and warned about from the writer thread, at most once a second.
//
// The writer thread takes the scheduling of the thread that constructs this: construct it
// where the middleware threads are made (after prepare_middleware_threads), not on the loop.
#include <pthread.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "talus/bus.hpp"
#include "talus/spsc_ring.hpp"

namespace talus::bus {

template <typename T>
class DeferredWriter {
 public:
  // `widest`: a sample as large as any to come (bounded sequences at their bound), so that
  // queueing one reuses the ring's storage. `capacity` samples may wait at once.
  DeferredWriter(std::unique_ptr<Writer<T>> writer, std::size_t capacity, const T& widest,
                 std::chrono::milliseconds period)
      : writer_(std::move(writer)), ring_(capacity, widest), period_(period), thread_([this] { run(); }) {
    pthread_setname_np(thread_.native_handle(), "talus-deferred");  // 15 characters at most
  }

  ~DeferredWriter() {
    {
      std::lock_guard<std::mutex> lk(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    thread_.join();  // run() writes what is still queued before it returns
  }
  DeferredWriter(const DeferredWriter&) = delete;
  DeferredWriter& operator=(const DeferredWriter&) = delete;

  // The loop's side: copies `sample` into the ring, no allocation, no lock, no system call.
  bool write(const T& sample) { return ring_.push(sample); }

  uint64_t refused() const { return ring_.refused(); }
  uint64_t written() const { return written_.load(std::memory_order_relaxed); }
  const EndpointStatus& status() const { return writer_->status(); }

 private:
  void run() {
    std::unique_lock<std::mutex> lk(mutex_);
    while (!stop_) {
      wake_.wait_for(lk, period_, [this] { return stop_; });
      lk.unlock();
      drain();
      lk.lock();
    }
    lk.unlock();
    drain();
  }

  void drain() {
    while (const T* s = ring_.front()) {
      writer_->write(*s);
      ring_.pop();
      written_.fetch_add(1, std::memory_order_relaxed);
    }
    const uint64_t refused = ring_.refused();
    const auto now = std::chrono::steady_clock::now();
    if (refused != refused_warned_ && now - last_warning_ >= std::chrono::seconds(1)) {
      spdlog::warn("{}: {} samples not published: the writer thread fell {} samples behind", writer_->topic_name(),
                   refused - refused_warned_, ring_.capacity());
      refused_warned_ = refused;
      last_warning_ = now;
    }
  }

  std::unique_ptr<Writer<T>> writer_;
  SpscRing<T> ring_;
  std::chrono::milliseconds period_;
  std::atomic<uint64_t> written_{0};
  uint64_t refused_warned_ = 0;  // writer thread only
  std::chrono::steady_clock::time_point last_warning_{};
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;  // last: starts once everything above is constructed
};

}  // namespace talus::bus
