#pragma once
// udp: an FPGA or microcontroller that streams SensorFrames ("TSF1") at its own rate (1 kHz)
// and takes one CommandFrame ("TCF1") back per frame (wire format: udp_frames.hpp,
// docs/udp-frames.md; backend: docs/backends/udp.md).
//
// The device sets the tick (Pacing::Device): read() blocks until the next valid frame. Every
// datagram is validated (peer address, length, magic, version, CRC, finite values, device
// kind) and classified by sequence number; nothing that fails is turned into a sample. When
// several valid frames are queued (the bridge fell behind), the newest one in sequence order
// is used and the older ones are counted late. A device silent for device_timeout_ns gets
// disabled zero-current commands until it streams again.
#include <netinet/in.h>

#include <array>
#include <cstdint>
#include <functional>
#include <string>

#include "talus/bridge/backend.hpp"
#include "talus/bridge/udp_frames.hpp"

namespace talus::bridge {

struct UdpOptions {
  std::string bind_address = "127.0.0.1";  // local IPv4 address SensorFrames arrive on
  uint16_t bind_port = 27001;
  std::string device_address =
      "127.0.0.1";               // device IPv4 address: CommandFrames go here, frames from elsewhere are refused
  uint16_t device_port = 27002;  // device's command port
  int64_t device_timeout_ns = 20'000'000;  // no valid frame for this long -> device silent
  int receive_buffer_bytes = 1 << 20;      // SO_RCVBUF request (the kernel may cap it at rmem_max)
  msg::DeviceKind device_kind = msg::DEVICE_KIND_SERIES_ELASTIC;  // from talus.yaml; frames of another kind are refused
  // Polled while read() waits; returning true makes read() give up (process shutdown).
  std::function<bool()> should_stop;
};

// What the backend saw, beyond the BridgeCounters it reports (logs, tests).
struct UdpStats {
  uint64_t datagrams = 0;         // every datagram received
  uint64_t accepted = 0;          // frames turned into samples
  uint64_t superseded = 0;        // valid and in order, but a newer one was queued behind (also in frames_late)
  uint64_t backlog_at_start = 0;  // valid frames queued before the first read(): stale, skipped, not a fault
  uint64_t late = 0;              // older than a frame already accepted (reordered)
  uint64_t duplicate = 0;
  uint64_t missing = 0;                     // sequence numbers skipped when a newer frame was accepted
  std::array<uint64_t, 6> decode_errors{};  // indexed by udp::DecodeError
  uint64_t foreign_peer = 0;                // from an address other than device_address
  uint64_t wrong_kind = 0;                  // device kind flag differs from talus.yaml
  uint64_t resyncs = 0;                     // device restarted its sequence
  uint64_t commands_sent = 0;
  uint64_t silent_commands_sent = 0;  // disabled zero commands sent while the device was silent
  uint64_t send_errors = 0;
  uint64_t silences = 0;     // episodes of device silence
  uint64_t corrupt() const;  // decode errors + foreign peer + wrong kind
};

class UdpBackend : public Backend {
 public:
  // Opens and binds the socket; throws std::runtime_error naming the address on failure.
  explicit UdpBackend(UdpOptions o);
  ~UdpBackend() override;
  UdpBackend(const UdpBackend&) = delete;
  UdpBackend& operator=(const UdpBackend&) = delete;

  std::string name() const override { return "udp"; }
  msg::DeviceKind device_kind() const override { return o_.device_kind; }
  Pacing pacing() const override { return Pacing::Device; }
  bool read(msg::SensorSample& out) override;
  void write(const ActuatorFrame& frame) override;
  void safe_stop() override;
  std::string error() const override { return error_; }
  void add_counters(msg::BridgeCounters& c) const override;

  const UdpStats& stats() const { return stats_; }
  uint16_t bound_port() const { return bound_port_; }  // the actual port (bind_port 0 picks one)
  bool device_silent() const { return silent_; }
  // Sequence number of the newest accepted frame (what the next command answers).
  uint32_t last_sequence() const { return last_sequence_; }

 private:
  // Per-cause log limiter: a few lines per second, then a count of what was left out.
  struct LogLimit {
    int64_t window_start_ns = 0;
    uint32_t in_window = 0;
    uint64_t suppressed = 0;
  };
  enum LogCause { kLogDecode, kLogPeer, kLogKind, kLogLate, kLogDuplicate, kLogGap, kLogSocket, kLogCount };

  bool drain(int64_t now_ns);  // true if a new frame was accepted into candidate_
  void on_datagram(const uint8_t* data, std::size_t n, const sockaddr_in& peer, int64_t now_ns);
  void send_command(bool enable, double current_a, bool silent);
  void enter_silence(int64_t now_ns);
  bool log_allowed(LogCause cause, int64_t now_ns);

  UdpOptions o_;
  int fd_ = -1;
  sockaddr_in device_{};
  uint16_t bound_port_ = 0;
  udp::FrameSequence sequence_;  // gaps, duplicates, late frames and a restarted device
  udp::SensorFrame candidate_{};
  bool have_candidate_ = false;
  bool started_ = false;  // a first sample was produced
  uint32_t last_sequence_ = 0;
  uint32_t command_sequence_ = 0;
  int64_t last_valid_ns_ = 0;  // monotonic time of the newest accepted frame (or construction)
  int64_t last_silent_command_ns_ = 0;
  bool silent_ = false;
  std::string error_;
  UdpStats stats_;
  std::array<LogLimit, kLogCount> log_{};
  std::array<uint8_t, 2048> rx_{};
  std::array<uint8_t, udp::kCommandFrameSize> tx_{};
};

// "a.b.c.d:port" of an IPv4 socket address.
std::string to_string(const sockaddr_in& a);

}  // namespace talus::bridge
