#include "talus/bridge/udp_backend.hpp"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "talus/clock.hpp"

namespace talus::bridge {
namespace {

constexpr int64_t kMaxWaitNs = 20'000'000;              // read() polls should_stop at least this often
constexpr int64_t kSilentCommandPeriodNs = 10'000'000;  // disabled zero commands while the device is silent
constexpr uint32_t kLogLinesPerSecond = 5;

uint32_t saturate(uint64_t v) {
  return static_cast<uint32_t>(std::min<uint64_t>(v, std::numeric_limits<uint32_t>::max()));
}

in_addr parse_ipv4(const std::string& text, const char* what) {
  in_addr a{};
  if (::inet_pton(AF_INET, text.c_str(), &a) != 1) {
    throw std::runtime_error(std::string("udp: ") + what + " '" + text + "' is not an IPv4 address");
  }
  return a;
}

const char* cause_name(int cause) {
  static const char* names[] = {"decode", "peer", "device kind", "late", "duplicate", "gap", "socket"};
  return names[cause];
}

}  // namespace

std::string to_string(const sockaddr_in& a) {
  char buf[INET_ADDRSTRLEN] = {0};
  ::inet_ntop(AF_INET, &a.sin_addr, buf, sizeof(buf));
  return std::string(buf) + ":" + std::to_string(ntohs(a.sin_port));
}

uint64_t UdpStats::corrupt() const {
  uint64_t n = foreign_peer + wrong_kind;
  for (std::size_t i = 1; i < decode_errors.size(); ++i) n += decode_errors[i];
  return n;
}

UdpBackend::UdpBackend(UdpOptions o) : o_(std::move(o)) {
  if (o_.device_timeout_ns <= 0) throw std::invalid_argument("udp: device_timeout must be positive");
  device_.sin_family = AF_INET;
  device_.sin_addr = parse_ipv4(o_.device_address, "device_address");
  device_.sin_port = htons(o_.device_port);
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_addr = parse_ipv4(o_.bind_address, "bind_address");
  local.sin_port = htons(o_.bind_port);

  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("udp: socket(): ") + std::strerror(errno));
  if (o_.receive_buffer_bytes > 0 &&
      ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &o_.receive_buffer_bytes, sizeof(o_.receive_buffer_bytes)) != 0) {
    spdlog::warn("udp: cannot set SO_RCVBUF to {} bytes ({})", o_.receive_buffer_bytes, std::strerror(errno));
  }
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof(local)) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error("udp: cannot bind " + to_string(local) +
                             " (bind_address/bind_port): " + std::strerror(err));
  }
  sockaddr_in bound{};
  socklen_t len = sizeof(bound);
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &len);
  bound_port_ = ntohs(bound.sin_port);
  last_valid_ns_ = monotonic_ns();  // silence is measured from start until the first frame
  spdlog::info("udp: listening on {}, device {}, device timeout {:.1f} ms", to_string(bound), to_string(device_),
               o_.device_timeout_ns / 1e6);
}

UdpBackend::~UdpBackend() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpBackend::log_allowed(LogCause cause, int64_t now_ns) {
  LogLimit& l = log_[cause];
  if (now_ns - l.window_start_ns >= 1'000'000'000) {
    if (l.suppressed) {
      spdlog::warn("udp: {} more {} problems in the last second not shown", l.suppressed, cause_name(cause));
    }
    l = LogLimit{now_ns, 0, 0};
  }
  if (l.in_window < kLogLinesPerSecond) {
    ++l.in_window;
    return true;
  }
  ++l.suppressed;
  return false;
}

void UdpBackend::on_datagram(const uint8_t* data, std::size_t n, const sockaddr_in& peer, int64_t now_ns) {
  ++stats_.datagrams;
  if (peer.sin_addr.s_addr != device_.sin_addr.s_addr) {
    ++stats_.foreign_peer;
    if (log_allowed(kLogPeer, now_ns)) {
      spdlog::warn("udp: refused {} bytes from {}: not the device address {}", n, to_string(peer), o_.device_address);
    }
    return;
  }
  udp::SensorFrame f;
  const udp::DecodeError e = udp::decode(data, n, f);
  if (e != udp::DecodeError::None) {
    ++stats_.decode_errors[static_cast<std::size_t>(e)];
    if (log_allowed(kLogDecode, now_ns)) {
      spdlog::warn("udp: refused frame from {}: {} ({} bytes, expected {})", to_string(peer), udp::to_string(e), n,
                   udp::kSensorFrameSize);
    }
    return;
  }
  const bool series_elastic = (f.flags & udp::kFlagSeriesElastic) != 0;
  if (series_elastic != (o_.device_kind == msg::DEVICE_KIND_SERIES_ELASTIC)) {
    ++stats_.wrong_kind;
    if (log_allowed(kLogKind, now_ns)) {
      spdlog::warn("udp: refused frame {} from {}: it is from a {} device, talus.yaml says {}", f.sequence,
                   to_string(peer), series_elastic ? "series-elastic" : "cable",
                   o_.device_kind == msg::DEVICE_KIND_SERIES_ELASTIC ? "series_elastic" : "cable");
    }
    return;
  }
  const auto v = sequence_.on_frame(f.sequence);
  if (v.resynced) {
    // A run of in-order frames all behind the newest: the device restarted its counter.
    spdlog::warn("udp: device {} restarted its sequence ({} after {}); resynchronised", to_string(peer), f.sequence,
                 v.previous);
    ++stats_.resyncs;
  }
  if (v.arrival == udp::Arrival::Late) {
    ++stats_.late;
    if (log_allowed(kLogLate, now_ns)) {
      spdlog::warn("udp: dropped late frame {} from {} (newest is {})", f.sequence, to_string(peer), v.previous);
    }
    return;
  }
  if (v.arrival == udp::Arrival::Duplicate) {
    ++stats_.duplicate;
    if (log_allowed(kLogDuplicate, now_ns)) {
      spdlog::warn("udp: dropped duplicate frame {} from {}", f.sequence, to_string(peer));
    }
    return;
  }
  if (v.missing) {
    stats_.missing += v.missing;
    if (log_allowed(kLogGap, now_ns)) {
      spdlog::warn("udp: {} frame(s) missing before {} from {}", v.missing, f.sequence, to_string(peer));
    }
  }
  if (have_candidate_) {
    // An older valid frame queued behind this one is never used. Before the first sample the
    // queue is what the device sent while the bridge was starting: stale, not a link fault.
    ++(started_ ? stats_.superseded : stats_.backlog_at_start);
  }
  candidate_ = f;
  have_candidate_ = true;
}

bool UdpBackend::drain(int64_t now_ns) {
  for (;;) {
    sockaddr_in peer{};
    socklen_t len = sizeof(peer);
    // MSG_TRUNC: the real length of an oversized datagram, so it is refused as "wrong length".
    const ssize_t n =
        ::recvfrom(fd_, rx_.data(), rx_.size(), MSG_DONTWAIT | MSG_TRUNC, reinterpret_cast<sockaddr*>(&peer), &len);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK && log_allowed(kLogSocket, now_ns)) {
        spdlog::error("udp: receive on port {} failed: {}", bound_port_, std::strerror(errno));
      }
      break;
    }
    on_datagram(rx_.data(), static_cast<std::size_t>(n), peer, now_ns);
  }
  return have_candidate_;
}

void UdpBackend::enter_silence(int64_t now_ns) {
  silent_ = true;
  ++stats_.silences;
  error_ = "device silent: no valid frame from " + o_.device_address + " for " +
           std::to_string((now_ns - last_valid_ns_) / 1'000'000) + " ms (device_timeout_ms " +
           std::to_string(o_.device_timeout_ns / 1'000'000) + "); sending disabled zero-current commands";
  spdlog::error("udp: {}", error_);
}

bool UdpBackend::read(msg::SensorSample& out) {
  have_candidate_ = false;
  for (;;) {
    int64_t now = monotonic_ns();
    if (drain(now)) break;
    if (o_.should_stop && o_.should_stop()) {
      error_ = silent_ ? error_ + "; stopped while waiting" : "stopped while waiting for a frame";
      return false;
    }
    if (!silent_ && now - last_valid_ns_ >= o_.device_timeout_ns) enter_silence(now);
    if (silent_ && now - last_silent_command_ns_ >= kSilentCommandPeriodNs) {
      send_command(false, 0.0, true);
      last_silent_command_ns_ = now;
    }
    const int64_t until =
        silent_ ? last_silent_command_ns_ + kSilentCommandPeriodNs : last_valid_ns_ + o_.device_timeout_ns;
    const int64_t wait_ns = std::clamp<int64_t>(until - now, 0, kMaxWaitNs);
    pollfd p{fd_, POLLIN, 0};
    const timespec ts = to_timespec(wait_ns);
    ::ppoll(&p, 1, &ts, nullptr);
  }
  const int64_t now = monotonic_ns();
  if (silent_) {
    spdlog::info("udp: device {} streaming again after {:.1f} ms of silence (frame {})", o_.device_address,
                 (now - last_valid_ns_) / 1e6, candidate_.sequence);
    silent_ = false;
    error_.clear();
  }
  if (!started_) {
    started_ = true;
    spdlog::info(
        "udp: first frame {} from {}{}", candidate_.sequence, o_.device_address,
        stats_.backlog_at_start
            ? fmt::format(" ({} older frames queued while the bridge started were skipped)", stats_.backlog_at_start)
            : std::string());
  }
  last_valid_ns_ = now;
  last_sequence_ = candidate_.sequence;
  ++stats_.accepted;
  udp::to_sample(candidate_, out);
  return true;
}

void UdpBackend::send_command(bool enable, double current_a, bool silent) {
  udp::CommandFrame c;
  c.sequence = ++command_sequence_;
  c.answers_sequence = last_sequence_;
  // Disabled means zero: the device never sees a current it should not apply.
  const bool on = enable && !silent_ && std::isfinite(current_a);
  c.flags = on ? 1 : 0;
  c.current_a = on ? current_a : 0.0;
  const std::size_t n = udp::encode(c, tx_.data());
  const ssize_t sent =
      ::sendto(fd_, tx_.data(), n, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&device_), sizeof(device_));
  if (sent != static_cast<ssize_t>(n)) {
    ++stats_.send_errors;
    if (log_allowed(kLogSocket, monotonic_ns())) {
      spdlog::error("udp: sending command {} to {} failed: {}", c.sequence, to_string(device_),
                    sent < 0 ? std::strerror(errno) : "short write");
    }
    return;
  }
  ++(silent ? stats_.silent_commands_sent : stats_.commands_sent);
}

void UdpBackend::write(const ActuatorFrame& f) { send_command(f.enable, f.current_a, false); }

void UdpBackend::safe_stop() {
  send_command(false, 0.0, false);
  const auto& s = stats_;
  const auto& d = s.decode_errors;
  using E = udp::DecodeError;
  const auto at = [&](E e) { return d[static_cast<std::size_t>(e)]; };
  spdlog::info(
      "udp summary: datagrams={} accepted={} corrupt={} length={} magic={} version={} crc={} non_finite={} "
      "foreign_peer={} wrong_kind={} late={} superseded={} duplicate={} missing={} backlog_at_start={} resyncs={} "
      "commands={} silent_commands={} send_errors={} silences={}",
      s.datagrams, s.accepted, s.corrupt(), at(E::Length), at(E::Magic), at(E::Version), at(E::Crc), at(E::NonFinite),
      s.foreign_peer, s.wrong_kind, s.late, s.superseded, s.duplicate, s.missing, s.backlog_at_start, s.resyncs,
      s.commands_sent, s.silent_commands_sent, s.send_errors, s.silences);
}

void UdpBackend::add_counters(msg::BridgeCounters& c) const {
  c.frames_corrupt(saturate(uint64_t{c.frames_corrupt()} + stats_.corrupt()));
  c.frames_late(saturate(uint64_t{c.frames_late()} + stats_.late + stats_.superseded));
  c.frames_duplicate(saturate(uint64_t{c.frames_duplicate()} + stats_.duplicate));
  c.frames_missing(saturate(uint64_t{c.frames_missing()} + stats_.missing));
}

}  // namespace talus::bridge
