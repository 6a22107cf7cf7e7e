#include "talus/bridge/udp_frames.hpp"

#include <zlib.h>

#include <cmath>
#include <cstring>

namespace talus::bridge::udp {
namespace {

class Writer {
 public:
  explicit Writer(uint8_t* p) : p_(p) {}
  template <typename T>
  void put(T v) {
    uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    // Wire order is little-endian; this code runs on little-endian hosts (x86-64, aarch64).
    static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "big-endian hosts need byte swapping here");
    std::memcpy(p_ + n_, b, sizeof(T));
    n_ += sizeof(T);
  }
  void bytes(const char* s, std::size_t n) {
    std::memcpy(p_ + n_, s, n);
    n_ += n;
  }
  std::size_t size() const { return n_; }

 private:
  uint8_t* p_;
  std::size_t n_ = 0;
};

class Reader {
 public:
  explicit Reader(const uint8_t* p) : p_(p) {}
  template <typename T>
  T get() {
    T v;
    std::memcpy(&v, p_ + n_, sizeof(T));
    n_ += sizeof(T);
    return v;
  }
  void skip(std::size_t n) { n_ += n; }

 private:
  const uint8_t* p_;
  std::size_t n_ = 0;
};

DecodeError check_envelope(const uint8_t* in, std::size_t n, std::size_t expected, const std::array<char, 4>& magic) {
  if (n != expected) return DecodeError::Length;
  if (std::memcmp(in, magic.data(), 4) != 0) return DecodeError::Magic;
  if (in[4] != kVersion) return DecodeError::Version;
  uint32_t crc;
  std::memcpy(&crc, in + n - 4, 4);
  if (crc != crc32(in, n - 4)) return DecodeError::Crc;
  return DecodeError::None;
}

}  // namespace

const char* to_string(DecodeError e) {
  switch (e) {
    case DecodeError::None:
      return "ok";
    case DecodeError::Length:
      return "wrong length";
    case DecodeError::Magic:
      return "wrong magic";
    case DecodeError::Version:
      return "unsupported version";
    case DecodeError::Crc:
      return "CRC mismatch";
    case DecodeError::NonFinite:
      return "non-finite value";
  }
  return "?";
}

uint32_t crc32(const uint8_t* data, std::size_t n) { return static_cast<uint32_t>(::crc32_z(0, data, n)); }

std::size_t encode(const SensorFrame& f, uint8_t* out) {
  Writer w(out);
  w.bytes(kSensorMagic.data(), 4);
  w.put<uint8_t>(kVersion);
  w.put<uint8_t>(0);  // reserved
  w.put<uint16_t>(f.flags);
  w.put<uint32_t>(f.sequence);
  w.put<uint64_t>(f.hw_time_ns);
  w.put<uint16_t>(f.valid_mask);
  w.put<uint16_t>(0);  // reserved
  w.put<int32_t>(f.motor_encoder_counts);
  w.put<uint16_t>(f.spring_pot_adc);
  w.put<uint16_t>(f.arch_fsr_adc);
  w.put<int16_t>(f.motor_current_adc);
  w.put<int32_t>(f.ankle_encoder_counts);
  w.put<int32_t>(f.load_cell_adc);
  w.put<uint16_t>(f.heel_fsr_adc);
  w.put<uint16_t>(f.toe_fsr_adc);
  for (double v : f.si) w.put<double>(v);
  const uint32_t crc = crc32(out, w.size());
  w.put<uint32_t>(crc);
  return w.size();
}

std::size_t encode(const CommandFrame& f, uint8_t* out) {
  Writer w(out);
  w.bytes(kCommandMagic.data(), 4);
  w.put<uint8_t>(kVersion);
  w.put<uint8_t>(0);
  w.put<uint16_t>(f.flags);
  w.put<uint32_t>(f.sequence);
  w.put<uint32_t>(f.answers_sequence);
  w.put<double>(f.current_a);
  const uint32_t crc = crc32(out, w.size());
  w.put<uint32_t>(crc);
  return w.size();
}

DecodeError decode(const uint8_t* in, std::size_t n, SensorFrame& f) {
  if (const auto e = check_envelope(in, n, kSensorFrameSize, kSensorMagic); e != DecodeError::None) return e;
  Reader r(in);
  r.skip(6);
  SensorFrame g;
  g.flags = r.get<uint16_t>();
  g.sequence = r.get<uint32_t>();
  g.hw_time_ns = r.get<uint64_t>();
  g.valid_mask = r.get<uint16_t>();
  r.skip(2);
  g.motor_encoder_counts = r.get<int32_t>();
  g.spring_pot_adc = r.get<uint16_t>();
  g.arch_fsr_adc = r.get<uint16_t>();
  g.motor_current_adc = r.get<int16_t>();
  g.ankle_encoder_counts = r.get<int32_t>();
  g.load_cell_adc = r.get<int32_t>();
  g.heel_fsr_adc = r.get<uint16_t>();
  g.toe_fsr_adc = r.get<uint16_t>();
  for (double& v : g.si) {
    v = r.get<double>();
    if (!std::isfinite(v)) return DecodeError::NonFinite;
  }
  f = g;
  return DecodeError::None;
}

DecodeError decode(const uint8_t* in, std::size_t n, CommandFrame& f) {
  if (const auto e = check_envelope(in, n, kCommandFrameSize, kCommandMagic); e != DecodeError::None) return e;
  Reader r(in);
  r.skip(6);
  CommandFrame g;
  g.flags = r.get<uint16_t>();
  g.sequence = r.get<uint32_t>();
  g.answers_sequence = r.get<uint32_t>();
  g.current_a = r.get<double>();
  if (!std::isfinite(g.current_a)) return DecodeError::NonFinite;
  f = g;
  return DecodeError::None;
}

void to_sample(const SensorFrame& f, msg::SensorSample& s) {
  s.device_kind((f.flags & kFlagSeriesElastic) ? msg::DEVICE_KIND_SERIES_ELASTIC : msg::DEVICE_KIND_CABLE);
  s.hw_time_ns(static_cast<int64_t>(f.hw_time_ns));
  s.hw_estop_active((f.flags & kFlagEstop) != 0);
  s.transmission_position_m(f.si[kTransmissionPosition]);
  s.transmission_velocity_mps(f.si[kTransmissionVelocity]);
  s.heel_position_m(f.si[kHeelPosition]);
  s.heel_velocity_mps(f.si[kHeelVelocity]);
  s.spring_deflection_m(f.si[kSpringDeflection]);
  s.motor_current_a(f.si[kMotorCurrent]);
  s.arch_fsr_v(f.si[kArchFsr]);
  s.ankle_angle_rad(f.si[kAnkleAngle]);
  s.ankle_velocity_radps(f.si[kAnkleVelocity]);
  s.motor_angle_rad(f.si[kMotorAngle]);
  s.motor_velocity_radps(f.si[kMotorVelocity]);
  s.cable_tension_n(f.si[kCableTension]);
  s.heel_fsr_v(f.si[kHeelFsr]);
  s.toe_fsr_v(f.si[kToeFsr]);
  auto& r = s.raw();
  r.motor_encoder_counts(f.motor_encoder_counts);
  r.spring_pot_adc(f.spring_pot_adc);
  r.arch_fsr_adc(f.arch_fsr_adc);
  r.motor_current_adc(f.motor_current_adc);
  r.ankle_encoder_counts(f.ankle_encoder_counts);
  r.load_cell_adc(f.load_cell_adc);
  r.heel_fsr_adc(f.heel_fsr_adc);
  r.toe_fsr_adc(f.toe_fsr_adc);
  auto& v = s.valid();
  const auto bit = [&](int i) { return (f.valid_mask >> i) & 1u; };
  v.transmission(bit(0));
  v.spring(bit(1));
  v.motor_current(bit(2));
  v.arch_fsr(bit(3));
  v.ankle(bit(4));
  v.motor_angle(bit(5));
  v.cable_tension(bit(6));
  v.heel_fsr(bit(7));
  v.toe_fsr(bit(8));
  s.truth().present(false);  // hardware has no ground truth
}

SensorFrame from_sample(const msg::SensorSample& s, uint32_t sequence) {
  SensorFrame f;
  f.sequence = sequence;
  f.hw_time_ns = static_cast<uint64_t>(s.hw_time_ns());
  f.flags = static_cast<uint16_t>((s.hw_estop_active() ? kFlagEstop : 0) |
                                  (s.device_kind() == msg::DEVICE_KIND_SERIES_ELASTIC ? kFlagSeriesElastic : 0));
  const auto& v = s.valid();
  f.valid_mask = static_cast<uint16_t>(v.transmission() | v.spring() << 1 | v.motor_current() << 2 | v.arch_fsr() << 3 |
                                       v.ankle() << 4 | v.motor_angle() << 5 | v.cable_tension() << 6 |
                                       v.heel_fsr() << 7 | v.toe_fsr() << 8);
  const auto& r = s.raw();
  f.motor_encoder_counts = r.motor_encoder_counts();
  f.spring_pot_adc = r.spring_pot_adc();
  f.arch_fsr_adc = r.arch_fsr_adc();
  f.motor_current_adc = r.motor_current_adc();
  f.ankle_encoder_counts = r.ankle_encoder_counts();
  f.load_cell_adc = r.load_cell_adc();
  f.heel_fsr_adc = r.heel_fsr_adc();
  f.toe_fsr_adc = r.toe_fsr_adc();
  f.si = {s.transmission_position_m(),
          s.transmission_velocity_mps(),
          s.heel_position_m(),
          s.heel_velocity_mps(),
          s.spring_deflection_m(),
          s.motor_current_a(),
          s.arch_fsr_v(),
          s.ankle_angle_rad(),
          s.ankle_velocity_radps(),
          s.motor_angle_rad(),
          s.motor_velocity_radps(),
          s.cable_tension_n(),
          s.heel_fsr_v(),
          s.toe_fsr_v(),
          0.0};
  return f;
}

Arrival SequenceTracker::on_frame(uint32_t seq, uint32_t& missing) {
  missing = 0;
  if (!started) {
    started = true;
    last = seq;
    return Arrival::First;
  }
  const int32_t delta = static_cast<int32_t>(seq - last);  // wrap-around safe
  if (delta == 0) return Arrival::Duplicate;
  if (delta < 0) return Arrival::Late;
  missing = static_cast<uint32_t>(delta - 1);
  last = seq;
  return missing ? Arrival::Gap : Arrival::Next;
}

}  // namespace talus::bridge::udp
