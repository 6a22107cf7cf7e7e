// The UDP wire format (docs/udp-frames.md): byte layout, CRC, every decode error, sample
// conversion and sequence classification including wrap-around.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "talus/bridge/udp_frames.hpp"

using namespace talus;
using namespace talus::bridge::udp;

namespace {

SensorFrame sample_frame() {
  SensorFrame f;
  f.sequence = 0x01020304;
  f.hw_time_ns = 0x1122334455667788ull;
  f.flags = kFlagEstop | kFlagSeriesElastic;
  f.valid_mask = 0x01AB;
  f.motor_encoder_counts = -123456;
  f.spring_pot_adc = 2345;
  f.arch_fsr_adc = 3456;
  f.motor_current_adc = -789;
  f.ankle_encoder_counts = 98765;
  f.load_cell_adc = -4321;
  f.heel_fsr_adc = 111;
  f.toe_fsr_adc = 222;
  for (std::size_t i = 0; i < f.si.size(); ++i) f.si[i] = 0.001 * static_cast<double>(i + 1) - 0.5;
  return f;
}

template <typename T>
T at(const std::vector<uint8_t>& b, std::size_t offset) {
  T v;
  std::memcpy(&v, b.data() + offset, sizeof(T));
  return v;
}

std::vector<uint8_t> encoded(const SensorFrame& f) {
  std::vector<uint8_t> b(kSensorFrameSize);
  EXPECT_EQ(encode(f, b.data()), kSensorFrameSize);
  return b;
}

std::vector<uint8_t> encoded(const CommandFrame& f) {
  std::vector<uint8_t> b(kCommandFrameSize);
  EXPECT_EQ(encode(f, b.data()), kCommandFrameSize);
  return b;
}

void reseal(std::vector<uint8_t>& b) {  // recompute the CRC after a deliberate change
  const uint32_t crc = crc32(b.data(), b.size() - 4);
  std::memcpy(b.data() + b.size() - 4, &crc, 4);
}

}  // namespace

TEST(UdpFrames, Crc32IsIeee8023) {
  const char* check = "123456789";  // the standard check value of CRC-32/ISO-HDLC (zlib)
  EXPECT_EQ(crc32(reinterpret_cast<const uint8_t*>(check), 9), 0xCBF43926u);
  EXPECT_EQ(crc32(nullptr, 0), 0u);
}

TEST(UdpFrames, SensorFrameLayoutMatchesTheDocument) {
  ASSERT_EQ(kSensorFrameSize, 170u);
  const auto f = sample_frame();
  const auto b = encoded(f);
  EXPECT_EQ(std::memcmp(b.data(), "TSF1", 4), 0);
  EXPECT_EQ(b[4], kVersion);
  EXPECT_EQ(b[5], 0);
  EXPECT_EQ(at<uint16_t>(b, 6), f.flags);
  EXPECT_EQ(at<uint32_t>(b, 8), f.sequence);
  EXPECT_EQ(b[8], 0x04);  // little-endian
  EXPECT_EQ(at<uint64_t>(b, 12), f.hw_time_ns);
  EXPECT_EQ(at<uint16_t>(b, 20), f.valid_mask);
  EXPECT_EQ(at<uint16_t>(b, 22), 0);
  EXPECT_EQ(at<int32_t>(b, 24), f.motor_encoder_counts);
  EXPECT_EQ(at<uint16_t>(b, 28), f.spring_pot_adc);
  EXPECT_EQ(at<uint16_t>(b, 30), f.arch_fsr_adc);
  EXPECT_EQ(at<int16_t>(b, 32), f.motor_current_adc);
  EXPECT_EQ(at<int32_t>(b, 34), f.ankle_encoder_counts);
  EXPECT_EQ(at<int32_t>(b, 38), f.load_cell_adc);
  EXPECT_EQ(at<uint16_t>(b, 42), f.heel_fsr_adc);
  EXPECT_EQ(at<uint16_t>(b, 44), f.toe_fsr_adc);
  for (std::size_t i = 0; i < f.si.size(); ++i) EXPECT_EQ(at<double>(b, 46 + 8 * i), f.si[i]) << i;
  EXPECT_EQ(at<uint32_t>(b, 166), crc32(b.data(), 166));
}

TEST(UdpFrames, CommandFrameLayoutMatchesTheDocument) {
  ASSERT_EQ(kCommandFrameSize, 28u);
  CommandFrame c;
  c.sequence = 77;
  c.answers_sequence = 76;
  c.flags = 1;
  c.current_a = -1.25;
  const auto b = encoded(c);
  EXPECT_EQ(std::memcmp(b.data(), "TCF1", 4), 0);
  EXPECT_EQ(b[4], kVersion);
  EXPECT_EQ(at<uint16_t>(b, 6), 1);
  EXPECT_EQ(at<uint32_t>(b, 8), 77u);
  EXPECT_EQ(at<uint32_t>(b, 12), 76u);
  EXPECT_EQ(at<double>(b, 16), -1.25);
  EXPECT_EQ(at<uint32_t>(b, 24), crc32(b.data(), 24));
}

TEST(UdpFrames, RoundTripKeepsEveryField) {
  const auto f = sample_frame();
  const auto b = encoded(f);
  SensorFrame g;
  ASSERT_EQ(decode(b.data(), b.size(), g), DecodeError::None);
  EXPECT_EQ(g.sequence, f.sequence);
  EXPECT_EQ(g.hw_time_ns, f.hw_time_ns);
  EXPECT_EQ(g.flags, f.flags);
  EXPECT_EQ(g.valid_mask, f.valid_mask);
  EXPECT_EQ(g.motor_encoder_counts, f.motor_encoder_counts);
  EXPECT_EQ(g.spring_pot_adc, f.spring_pot_adc);
  EXPECT_EQ(g.arch_fsr_adc, f.arch_fsr_adc);
  EXPECT_EQ(g.motor_current_adc, f.motor_current_adc);
  EXPECT_EQ(g.ankle_encoder_counts, f.ankle_encoder_counts);
  EXPECT_EQ(g.load_cell_adc, f.load_cell_adc);
  EXPECT_EQ(g.heel_fsr_adc, f.heel_fsr_adc);
  EXPECT_EQ(g.toe_fsr_adc, f.toe_fsr_adc);
  EXPECT_EQ(g.si, f.si);

  CommandFrame c{9, 8, 1, 3.5}, d;
  const auto cb = encoded(c);
  ASSERT_EQ(decode(cb.data(), cb.size(), d), DecodeError::None);
  EXPECT_EQ(d.sequence, 9u);
  EXPECT_EQ(d.answers_sequence, 8u);
  EXPECT_EQ(d.flags, 1);
  EXPECT_EQ(d.current_a, 3.5);
}

TEST(UdpFrames, WrongLengthIsRefused) {
  const auto b = encoded(sample_frame());
  SensorFrame g;
  EXPECT_EQ(decode(b.data(), 0, g), DecodeError::Length);
  EXPECT_EQ(decode(b.data(), b.size() - 1, g), DecodeError::Length);
  std::vector<uint8_t> longer = b;
  longer.push_back(0);
  EXPECT_EQ(decode(longer.data(), longer.size(), g), DecodeError::Length);
  const auto c = encoded(CommandFrame{1, 1, 1, 1.0});
  EXPECT_EQ(decode(c.data(), c.size(), g), DecodeError::Length);  // a command is no sensor frame
  CommandFrame k;
  EXPECT_EQ(decode(b.data(), b.size(), k), DecodeError::Length);
  EXPECT_EQ(decode(c.data(), c.size() - 4, k), DecodeError::Length);
}

TEST(UdpFrames, WrongMagicIsRefusedEvenWithAValidCrc) {
  auto b = encoded(sample_frame());
  std::memcpy(b.data(), "TCF1", 4);
  reseal(b);
  SensorFrame g;
  EXPECT_EQ(decode(b.data(), b.size(), g), DecodeError::Magic);
  auto c = encoded(CommandFrame{1, 1, 1, 1.0});
  c[0] = 'X';
  reseal(c);
  CommandFrame k;
  EXPECT_EQ(decode(c.data(), c.size(), k), DecodeError::Magic);
}

TEST(UdpFrames, OtherVersionsAreRefusedEvenWithAValidCrc) {
  for (uint8_t v : {uint8_t{0}, uint8_t{2}, uint8_t{255}}) {
    auto b = encoded(sample_frame());
    b[4] = v;
    reseal(b);
    SensorFrame g;
    EXPECT_EQ(decode(b.data(), b.size(), g), DecodeError::Version) << int(v);
    auto c = encoded(CommandFrame{1, 1, 1, 1.0});
    c[4] = v;
    reseal(c);
    CommandFrame k;
    EXPECT_EQ(decode(c.data(), c.size(), k), DecodeError::Version) << int(v);
  }
}

TEST(UdpFrames, EverySingleByteFlipIsDetected) {
  const auto good = encoded(sample_frame());
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (uint8_t mask : {uint8_t{0x01}, uint8_t{0x80}, uint8_t{0xFF}}) {
      auto b = good;
      b[i] ^= mask;
      SensorFrame g;
      g.sequence = 4242;
      const DecodeError e = decode(b.data(), b.size(), g);
      EXPECT_NE(e, DecodeError::None) << "byte " << i;
      if (i >= 5) {
        EXPECT_EQ(e, DecodeError::Crc) << "byte " << i;
      }
      EXPECT_EQ(g.sequence, 4242u) << "a refused frame must leave the output untouched";
    }
  }
  const auto cgood = encoded(CommandFrame{5, 4, 1, 2.0});
  for (std::size_t i = 5; i < cgood.size(); ++i) {
    auto c = cgood;
    c[i] ^= 0x10;
    CommandFrame k;
    EXPECT_EQ(decode(c.data(), c.size(), k), DecodeError::Crc) << "byte " << i;
  }
}

TEST(UdpFrames, NonFiniteValuesAreRefusedEvenWithAValidCrc) {
  const double bad[] = {std::nan(""), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  for (std::size_t slot = 0; slot < 15; ++slot) {
    for (double v : bad) {
      auto f = sample_frame();
      f.si[slot] = v;
      const auto b = encoded(f);  // encode seals it: the CRC is right, the value is not
      SensorFrame g;
      g.sequence = 7;
      EXPECT_EQ(decode(b.data(), b.size(), g), DecodeError::NonFinite) << slot;
      EXPECT_EQ(g.sequence, 7u);
    }
  }
  for (double v : bad) {
    const auto c = encoded(CommandFrame{1, 1, 1, v});
    CommandFrame k;
    EXPECT_EQ(decode(c.data(), c.size(), k), DecodeError::NonFinite);
  }
}

TEST(UdpFrames, ErrorNamesAreDistinct) {
  EXPECT_STREQ(to_string(DecodeError::None), "ok");
  EXPECT_STREQ(to_string(DecodeError::Length), "wrong length");
  EXPECT_STREQ(to_string(DecodeError::Magic), "wrong magic");
  EXPECT_STREQ(to_string(DecodeError::Version), "unsupported version");
  EXPECT_STREQ(to_string(DecodeError::Crc), "CRC mismatch");
  EXPECT_STREQ(to_string(DecodeError::NonFinite), "non-finite value");
}

TEST(UdpFrames, SampleConversionRoundTrips) {
  msg::SensorSample s;
  s.device_kind(msg::DEVICE_KIND_SERIES_ELASTIC);
  s.hw_time_ns(123'456'789);
  s.hw_estop_active(true);
  s.transmission_position_m(0.01);
  s.transmission_velocity_mps(0.02);
  s.heel_position_m(0.03);
  s.heel_velocity_mps(0.04);
  s.spring_deflection_m(0.05);
  s.motor_current_a(0.06);
  s.arch_fsr_v(0.07);
  s.ankle_angle_rad(0.08);
  s.ankle_velocity_radps(0.09);
  s.motor_angle_rad(0.10);
  s.motor_velocity_radps(0.11);
  s.cable_tension_n(0.12);
  s.heel_fsr_v(0.13);
  s.toe_fsr_v(0.14);
  s.raw().motor_encoder_counts(-5);
  s.raw().spring_pot_adc(6);
  s.raw().arch_fsr_adc(7);
  s.raw().motor_current_adc(-8);
  s.raw().ankle_encoder_counts(9);
  s.raw().load_cell_adc(-10);
  s.raw().heel_fsr_adc(11);
  s.raw().toe_fsr_adc(12);
  const auto f = from_sample(s, 99);
  EXPECT_EQ(f.sequence, 99u);
  msg::SensorSample t;
  t.truth().present(true);
  to_sample(f, t);
  EXPECT_FALSE(t.truth().present()) << "hardware has no ground truth";
  EXPECT_EQ(t.device_kind(), s.device_kind());
  EXPECT_EQ(t.hw_time_ns(), s.hw_time_ns());
  EXPECT_EQ(t.hw_estop_active(), true);
  EXPECT_EQ(t.heel_position_m(), 0.03);
  EXPECT_EQ(t.toe_fsr_v(), 0.14);
  EXPECT_EQ(t.cable_tension_n(), 0.12);
  EXPECT_EQ(t.raw(), s.raw());

  // Each validity flag travels on its own bit.
  for (int bit = 0; bit < 9; ++bit) {
    msg::SensorSample v;
    v.device_kind(msg::DEVICE_KIND_CABLE);
    bool* flags[] = {&v.valid().transmission(),  &v.valid().spring(),   &v.valid().motor_current(),
                     &v.valid().arch_fsr(),      &v.valid().ankle(),    &v.valid().motor_angle(),
                     &v.valid().cable_tension(), &v.valid().heel_fsr(), &v.valid().toe_fsr()};
    *flags[bit] = true;
    const auto g = from_sample(v, 1);
    EXPECT_EQ(g.valid_mask, 1u << bit);
    EXPECT_EQ(g.flags & kFlagSeriesElastic, 0);
    msg::SensorSample w;
    to_sample(g, w);
    EXPECT_EQ(w.valid(), v.valid()) << bit;
    EXPECT_EQ(w.device_kind(), msg::DEVICE_KIND_CABLE);
  }
}

TEST(UdpSequence, ClassifiesArrivals) {
  SequenceTracker t;
  uint32_t missing = 99;
  EXPECT_EQ(t.on_frame(10, missing), Arrival::First);
  EXPECT_EQ(missing, 0u);
  EXPECT_EQ(t.on_frame(11, missing), Arrival::Next);
  EXPECT_EQ(t.on_frame(11, missing), Arrival::Duplicate);
  EXPECT_EQ(t.on_frame(15, missing), Arrival::Gap);
  EXPECT_EQ(missing, 3u);
  EXPECT_EQ(t.on_frame(13, missing), Arrival::Late);
  EXPECT_EQ(missing, 0u);
  EXPECT_EQ(t.last, 15u) << "late and duplicate frames do not move the newest";
  EXPECT_EQ(t.on_frame(16, missing), Arrival::Next);
}

TEST(UdpSequence, WrapsAroundAtTwoToTheThirtyTwo) {
  SequenceTracker t;
  uint32_t missing = 0;
  t.on_frame(0xFFFFFFFEu, missing);
  EXPECT_EQ(t.on_frame(0xFFFFFFFFu, missing), Arrival::Next);
  EXPECT_EQ(t.on_frame(0u, missing), Arrival::Next);
  EXPECT_EQ(t.on_frame(0xFFFFFFFFu, missing), Arrival::Late);
  EXPECT_EQ(t.on_frame(0u, missing), Arrival::Duplicate);
  EXPECT_EQ(t.on_frame(3u, missing), Arrival::Gap);
  EXPECT_EQ(missing, 2u);

  SequenceTracker u;
  u.on_frame(0xFFFFFFFDu, missing);
  EXPECT_EQ(u.on_frame(1u, missing), Arrival::Gap);  // skips FFFFFFFE, FFFFFFFF, 0
  EXPECT_EQ(missing, 3u);
}

TEST(RestartDetector, ARunOfInOrderLateFramesMeansARestartedSender) {
  RestartDetector r;
  // Late frames out of order among themselves (reordering, duplicates on the wire) never add up.
  for (uint32_t k = 0; k < 3 * kResyncRun; ++k) EXPECT_FALSE(r.late(k % 2 == 0 ? 10 : 5));
  // kResyncRun in-order late frames in a row: the sender restarted.
  for (uint32_t k = 1; k < kResyncRun; ++k) EXPECT_FALSE(r.late(100 + k)) << k;
  EXPECT_TRUE(r.late(100 + kResyncRun));
  // A frame taken in order ends the run.
  RestartDetector s;
  for (uint32_t k = 1; k < kResyncRun; ++k) s.late(k);
  s.in_order();
  EXPECT_FALSE(s.late(kResyncRun));
}

TEST(FrameSequence, DropsLateAndDuplicateFramesAndResynchronisesOnARestartedSender) {
  FrameSequence q;
  EXPECT_EQ(q.on_frame(1000).arrival, Arrival::First);
  EXPECT_EQ(q.on_frame(1001).arrival, Arrival::Next);
  EXPECT_EQ(q.on_frame(1001).arrival, Arrival::Duplicate);
  const auto gap = q.on_frame(1005);
  EXPECT_EQ(gap.arrival, Arrival::Gap);
  EXPECT_EQ(gap.missing, 3u);
  EXPECT_EQ(q.on_frame(1003).arrival, Arrival::Late);
  // The sender restarts at 1: late, in order, kResyncRun of them; the last one resynchronises.
  for (uint32_t k = 1; k < kResyncRun; ++k) {
    const auto v = q.on_frame(k);
    EXPECT_EQ(v.arrival, Arrival::Late) << k;
    EXPECT_FALSE(v.resynced) << k;
  }
  const auto v = q.on_frame(kResyncRun);
  EXPECT_TRUE(v.resynced);
  EXPECT_EQ(v.previous, 1005u);
  EXPECT_EQ(v.arrival, Arrival::First) << "taken afresh after the resync";
  EXPECT_EQ(q.on_frame(kResyncRun + 1).arrival, Arrival::Next);
  // An in-order frame ends a run of late ones; a duplicate does not count as in order.
  FrameSequence r;
  r.on_frame(500);
  for (uint32_t k = 1; k < kResyncRun; ++k) r.on_frame(k);
  r.on_frame(501);
  EXPECT_FALSE(r.on_frame(kResyncRun).resynced);
}
