#include "udp_device.hpp"

#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace talus::emulator {
namespace {
namespace udp = bridge::udp;

constexpr uint64_t kLogLines = 20;  // problems logged one by one; the rest only counted

in_addr parse_ipv4(const std::string& text, const char* what) {
  in_addr a{};
  if (::inet_pton(AF_INET, text.c_str(), &a) != 1) {
    throw std::runtime_error(std::string(what) + " '" + text + "' is not an IPv4 address");
  }
  return a;
}

std::string addr(const sockaddr_in& a) {
  char buf[INET_ADDRSTRLEN] = {0};
  ::inet_ntop(AF_INET, &a.sin_addr, buf, sizeof(buf));
  return std::string(buf) + ":" + std::to_string(ntohs(a.sin_port));
}

bool every(uint32_t n, uint32_t seq) { return n != 0 && seq % n == 0; }

}  // namespace

UdpDevice::UdpDevice(const DeviceOptions& o, const bridge::SimSeaOptions& sim) : o_(o), sim_(sim) {
  if (o_.faults.reorder_every == 1) throw std::invalid_argument("--reorder-every must be 0 or >= 2");
  bridge_.sin_family = AF_INET;
  bridge_.sin_addr = parse_ipv4(o_.bridge_address, "--bridge-address");
  bridge_.sin_port = htons(o_.bridge_port);
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_addr = parse_ipv4(o_.bind_address, "--bind-address");
  local.sin_port = htons(o_.port);
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("socket(): ") + std::strerror(errno));
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof(local)) != 0) {
    const int err = errno;
    ::close(fd_);
    throw std::runtime_error("cannot bind " + addr(local) + ": " + std::strerror(err));
  }
  spdlog::info("device on {}, streaming to bridge {}, watchdog {:.1f} ms", addr(local), addr(bridge_),
               o_.watchdog_ns / 1e6);
}

UdpDevice::~UdpDevice() {
  if (fd_ >= 0) ::close(fd_);
}

void UdpDevice::receive_commands(int64_t now_ns) {
  udp::CommandFrame newest;
  bool have = false;
  for (;;) {
    sockaddr_in peer{};
    socklen_t len = sizeof(peer);
    const ssize_t n =
        ::recvfrom(fd_, rx_.data(), rx_.size(), MSG_DONTWAIT | MSG_TRUNC, reinterpret_cast<sockaddr*>(&peer), &len);
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    ++c_.commands_received;
    if (peer.sin_addr.s_addr != bridge_.sin_addr.s_addr) {
      ++c_.commands_foreign;
      if (logged_++ < kLogLines) spdlog::warn("refused command from {}: not the bridge address", addr(peer));
      continue;
    }
    udp::CommandFrame cmd;
    const auto e = udp::decode(rx_.data(), static_cast<std::size_t>(n), cmd);
    if (e != udp::DecodeError::None) {
      ++c_.commands_invalid;
      if (logged_++ < kLogLines)
        spdlog::warn("refused command from {}: {} ({} bytes)", addr(peer), udp::to_string(e), n);
      continue;
    }
    const auto v = command_sequence_.on_frame(cmd.sequence);
    if (v.resynced) {
      // As the bridge does for frames: a run of in-order "late" commands is a restarted bridge.
      spdlog::warn("bridge {} restarted its command sequence ({} after {}); resynchronised", addr(peer), cmd.sequence,
                   v.previous);
      ++c_.command_resyncs;
    }
    if (v.arrival == udp::Arrival::Late) {
      ++c_.commands_late;
      continue;
    }
    if (v.arrival == udp::Arrival::Duplicate) {
      ++c_.commands_duplicate;
      continue;
    }
    if (have) ++c_.commands_superseded;
    newest = cmd;
    have = true;
  }
  if (!have) return;
  // It must answer one of the last max_command_age frames sent (wrap-around safe).
  if (static_cast<uint32_t>(sequence_ - newest.answers_sequence) >= o_.max_command_age) {
    ++c_.commands_stale;
    return;
  }
  const bool enable = (newest.flags & 1u) != 0;
  held_ = bridge::ActuatorFrame{enable ? newest.current_a : 0.0, enable};
  have_command_ = true;
  last_command_ns_ = now_ns;
  ++c_.commands_applied;
  if (enable) ++c_.commands_enabled;
}

void UdpDevice::tick(int64_t now_ns) {
  receive_commands(now_ns);
  const bool fresh = have_command_ && now_ns - last_command_ns_ <= o_.watchdog_ns;
  if (!fresh) {
    if (!watchdog_zero_ && held_.enable) {  // it was driving: the device zeroes on its own
      ++c_.watchdog_trips;
      spdlog::warn("watchdog: no valid command for {:.1f} ms, current zero", (now_ns - last_command_ns_) / 1e6);
    }
    watchdog_zero_ = true;
    held_ = bridge::ActuatorFrame{};
    ++c_.watchdog_ticks;
  } else if (watchdog_zero_) {
    watchdog_zero_ = false;
    spdlog::info("commands arriving, following them");
  }
  ++c_.ticks;
  if (held_.enable && held_.current_a != 0.0) ++c_.ticks_driven;
  c_.last_current_a = held_.enable ? held_.current_a : 0.0;
  c_.max_current_a = std::max(c_.max_current_a, std::abs(c_.last_current_a));
  sim_.write(held_);  // applied over the coming period (zero-order hold), as the drive does
  sim_.read(sample_);
  send_frame(udp::from_sample(sample_, ++sequence_), true);
}

void UdpDevice::finish(int64_t now_ns) {
  FaultPlan saved = o_.faults;
  o_.faults = FaultPlan{};
  tick(now_ns);  // flushes a held frame, then one clean frame
  o_.faults = saved;
}

void UdpDevice::send_bytes(const uint8_t* data, std::size_t n, bool valid, uint32_t sequence) {
  const ssize_t sent =
      ::sendto(fd_, data, n, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&bridge_), sizeof(bridge_));
  if (sent != static_cast<ssize_t>(n)) {
    ++c_.send_errors;
    if (logged_++ < kLogLines) spdlog::warn("sending frame {} failed: {}", sequence, std::strerror(errno));
    return;
  }
  ++c_.datagrams_sent;
  if (!valid) {
    ++c_.expect_corrupt;
    return;
  }
  uint32_t missing = 0;
  switch (shadow_.on_frame(sequence, missing)) {
    case udp::Arrival::Late:
      ++c_.expect_late;
      break;
    case udp::Arrival::Duplicate:
      ++c_.expect_duplicate;
      break;
    default:
      c_.expect_missing += missing;
      break;
  }
}

void UdpDevice::send_frame(const udp::SensorFrame& f, bool faults) {
  const std::size_t n = udp::encode(f, tx_.data());
  ++c_.frames;
  c_.last_hw_time_ns = static_cast<int64_t>(f.hw_time_ns);
  c_.last_sequence = f.sequence;
  const FaultPlan& p = o_.faults;
  const uint32_t s = f.sequence;
  if (faults && every(p.drop_every, s)) {
    ++c_.dropped;
  } else if (faults && every(p.truncate_every, s)) {
    ++c_.truncated;
    send_bytes(tx_.data(), n - 8, false, s);
  } else if (faults && every(p.bad_version_every, s)) {
    ++c_.bad_version;
    tx_[4] = udp::kVersion + 1;
    const uint32_t crc = udp::crc32(tx_.data(), n - 4);
    std::memcpy(tx_.data() + n - 4, &crc, 4);  // little-endian host, as the codec
    send_bytes(tx_.data(), n, false, s);
  } else if (faults && every(p.corrupt_every, s)) {
    ++c_.corrupted;
    tx_[8 + s % (n - 12)] ^= 0xFF;  // a byte between the header and the CRC
    send_bytes(tx_.data(), n, false, s);
  } else if (faults && every(p.reorder_every, s) && !holding_) {
    ++c_.reordered;
    held_frame_ = tx_;
    held_sequence_ = s;
    holding_ = true;
    return;  // goes out after the next frame
  } else if (faults && every(p.duplicate_every, s)) {
    ++c_.duplicated;
    send_bytes(tx_.data(), n, true, s);
    send_bytes(tx_.data(), n, true, s);
  } else {
    send_bytes(tx_.data(), n, true, s);
  }
  if (holding_) {
    holding_ = false;
    send_bytes(held_frame_.data(), held_frame_.size(), true, held_sequence_);
  }
}

std::string UdpDevice::summary() const {
  std::ostringstream o;
  o << "ticks=" << c_.ticks << " frames=" << c_.frames << " datagrams_sent=" << c_.datagrams_sent
    << " dropped=" << c_.dropped << " truncated=" << c_.truncated << " bad_version=" << c_.bad_version
    << " corrupted=" << c_.corrupted << " reordered=" << c_.reordered << " duplicated=" << c_.duplicated
    << " expect_corrupt=" << c_.expect_corrupt << " expect_late=" << c_.expect_late
    << " expect_duplicate=" << c_.expect_duplicate << " expect_missing=" << c_.expect_missing
    << " commands_received=" << c_.commands_received << " commands_invalid=" << c_.commands_invalid
    << " commands_foreign=" << c_.commands_foreign << " commands_duplicate=" << c_.commands_duplicate
    << " commands_late=" << c_.commands_late << " commands_stale=" << c_.commands_stale
    << " commands_superseded=" << c_.commands_superseded << " command_resyncs=" << c_.command_resyncs
    << " commands_applied=" << c_.commands_applied << " commands_enabled=" << c_.commands_enabled
    << " ticks_driven=" << c_.ticks_driven << " watchdog_trips=" << c_.watchdog_trips
    << " watchdog_ticks=" << c_.watchdog_ticks << " send_errors=" << c_.send_errors
    << " last_current_a=" << c_.last_current_a << " max_current_a=" << c_.max_current_a
    << " last_hw_time_ns=" << c_.last_hw_time_ns << " last_sequence=" << c_.last_sequence;
  return o.str();
}

}  // namespace talus::emulator
