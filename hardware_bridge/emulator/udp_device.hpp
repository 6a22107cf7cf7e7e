#pragma once
// The device side of the UDP link (docs/udp-frames.md), as an FPGA would run it: each tick
// take the newest valid command, apply it to the simulated orthosis (SimSeaBackend on
// talus::world::SeaWorld) for one period, send the SensorFrame of the new state. The device
// fails safe on its own: without a valid command answering one of its last frames for
// watchdog_ns, the current is zero. Faults can be injected into the frames it sends.
#include <netinet/in.h>

#include <array>
#include <cstdint>
#include <string>

#include "talus/bridge/sim_sea_backend.hpp"
#include "talus/bridge/udp_frames.hpp"

namespace talus::emulator {

// Every N-th frame (by sequence number; 0 = never). When several match one frame the first
// in this order wins: drop, truncate, bad version, corrupt, reorder, duplicate.
struct FaultPlan {
  uint32_t drop_every = 0;         // not sent
  uint32_t truncate_every = 0;     // sent 8 bytes short
  uint32_t bad_version_every = 0;  // version byte 2, CRC recomputed (a well-formed frame of another version)
  uint32_t corrupt_every = 0;      // one payload byte flipped, CRC left as is
  uint32_t reorder_every = 0;      // held back and sent after the next frame (>= 2)
  uint32_t duplicate_every = 0;    // sent twice
};

struct DeviceOptions {
  std::string bind_address = "127.0.0.1";
  uint16_t port = 27002;  // commands arrive here
  std::string bridge_address = "127.0.0.1";
  uint16_t bridge_port = 27001;      // SensorFrames go here
  int64_t watchdog_ns = 10'000'000;  // no applicable command for this long -> zero current
  uint32_t max_command_age = 3;      // a command must answer one of the last N frames sent
  FaultPlan faults;
};

struct DeviceCounters {
  uint64_t ticks = 0;
  uint64_t frames = 0;  // SensorFrames produced (one per tick)
  uint64_t datagrams_sent = 0;
  uint64_t dropped = 0, truncated = 0, bad_version = 0, corrupted = 0, reordered = 0, duplicated = 0;
  // What a receiver keeping sequence order must count, from the datagrams in the order sent.
  uint64_t expect_corrupt = 0, expect_late = 0, expect_duplicate = 0, expect_missing = 0;
  uint64_t commands_received = 0;
  uint64_t commands_invalid = 0;  // failed decode (length, magic, version, CRC, non-finite)
  uint64_t commands_foreign = 0;  // not from the bridge address
  uint64_t commands_duplicate = 0, commands_late = 0;
  uint64_t commands_stale = 0;       // newest valid command answered too old a frame
  uint64_t commands_superseded = 0;  // valid, but a newer one arrived in the same tick
  uint64_t command_resyncs = 0;      // the bridge restarted its command sequence
  uint64_t commands_applied = 0;
  uint64_t commands_enabled = 0;  // applied with the drive-enable flag set
  uint64_t ticks_driven = 0;      // ticks with a non-zero current applied
  uint64_t watchdog_trips = 0;    // driving (enabled command) -> zeroed by the watchdog
  uint64_t watchdog_ticks = 0;    // ticks at zero because no applicable command was fresh
  uint64_t send_errors = 0;
  double last_current_a = 0.0;  // current applied during the last tick
  double max_current_a = 0.0;   // largest |current| applied in any tick
  int64_t last_hw_time_ns = 0;  // hw_time_ns of the last frame sent
  uint32_t last_sequence = 0;
};

class UdpDevice {
 public:
  // Binds the command socket; throws std::runtime_error naming the address.
  UdpDevice(const DeviceOptions& o, const bridge::SimSeaOptions& sim);
  ~UdpDevice();
  UdpDevice(const UdpDevice&) = delete;
  UdpDevice& operator=(const UdpDevice&) = delete;

  // One device tick at monotonic time now_ns.
  void tick(int64_t now_ns);
  // Sends a frame held for reordering and one last clean frame, so a receiver's counters
  // cover every injected fault.
  void finish(int64_t now_ns);

  const DeviceCounters& counters() const { return c_; }
  std::string summary() const;  // "key=value ..." of every counter

 private:
  void receive_commands(int64_t now_ns);
  void send_frame(const bridge::udp::SensorFrame& f, bool faults);
  void send_bytes(const uint8_t* data, std::size_t n, bool valid, uint32_t sequence);

  DeviceOptions o_;
  DeviceCounters c_;
  bridge::SimSeaBackend sim_;
  int fd_ = -1;
  sockaddr_in bridge_{};
  bridge::udp::FrameSequence command_sequence_;  // late, duplicate, or a restarted bridge
  bridge::udp::SequenceTracker shadow_;          // the receiver's view, for the expect_* counters
  bridge::ActuatorFrame held_{};
  bool have_command_ = false;
  int64_t last_command_ns_ = 0;
  bool watchdog_zero_ = true;
  uint32_t sequence_ = 0;  // of the last frame produced
  bool holding_ = false;   // a reordered frame waits to be sent
  std::array<uint8_t, bridge::udp::kSensorFrameSize> held_frame_{};
  uint32_t held_sequence_ = 0;
  uint64_t logged_ = 0;
  msg::SensorSample sample_;
  std::array<uint8_t, bridge::udp::kSensorFrameSize> tx_{};
  std::array<uint8_t, 2048> rx_{};
};

}  // namespace talus::emulator
