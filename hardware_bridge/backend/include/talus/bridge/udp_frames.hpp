#pragma once
// Wire format between the bridge and an FPGA/microcontroller over UDP (docs/udp-frames.md).
// Little-endian, packed, fixed length, CRC-32 (IEEE 802.3, as zlib) over every byte before it.
//   device -> bridge: SensorFrame  "TSF1", one per device tick (1 kHz)
//   bridge -> device: CommandFrame "TCF1", one per received SensorFrame
// Decoding validates length, magic, version and CRC; nothing unvalidated reaches the bridge.
#include <array>
#include <cstddef>
#include <cstdint>

#include "talus/contracts.hpp"

namespace talus::bridge::udp {

inline constexpr uint8_t kVersion = 1;
inline constexpr std::array<char, 4> kSensorMagic{'T', 'S', 'F', '1'};
inline constexpr std::array<char, 4> kCommandMagic{'T', 'C', 'F', '1'};

// Flags of a SensorFrame.
inline constexpr uint16_t kFlagEstop = 1;          // hardware e-stop input active
inline constexpr uint16_t kFlagSeriesElastic = 2;  // else cable device

struct SensorFrame {
  uint32_t sequence = 0;    // +1 per device tick
  uint64_t hw_time_ns = 0;  // device clock
  uint16_t flags = 0;
  uint16_t valid_mask = 0;  // bit i = SensorValidity field i in IDL order
  // Raw counts (RawCounts in the IDL)
  int32_t motor_encoder_counts = 0;
  uint16_t spring_pot_adc = 0;
  uint16_t arch_fsr_adc = 0;
  int16_t motor_current_adc = 0;
  int32_t ankle_encoder_counts = 0;
  int32_t load_cell_adc = 0;
  uint16_t heel_fsr_adc = 0;
  uint16_t toe_fsr_adc = 0;
  // SI values computed on the device (same fields and units as SensorSample)
  std::array<double, 15> si{};  // see kSiFields
};

// Order of SensorFrame::si.
enum SiField : std::size_t {
  kTransmissionPosition,
  kTransmissionVelocity,
  kHeelPosition,
  kHeelVelocity,
  kSpringDeflection,
  kMotorCurrent,
  kArchFsr,
  kAnkleAngle,
  kAnkleVelocity,
  kMotorAngle,
  kMotorVelocity,
  kCableTension,
  kHeelFsr,
  kToeFsr,
  kSpare
};

struct CommandFrame {
  uint32_t sequence = 0;          // +1 per command sent
  uint32_t answers_sequence = 0;  // SensorFrame.sequence this command follows
  uint16_t flags = 0;             // bit 0: drive enable
  double current_a = 0.0;
};

inline constexpr std::size_t kSensorFrameSize =
    4 + 1 + 1 + 2 + 4 + 8 + 2 + 2 + 4 + 2 + 2 + 2 + 4 + 4 + 2 + 2 + 15 * 8 + 4;
inline constexpr std::size_t kCommandFrameSize = 4 + 1 + 1 + 2 + 4 + 4 + 8 + 4;

enum class DecodeError { None, Length, Magic, Version, Crc, NonFinite };
const char* to_string(DecodeError e);

// CRC-32 of the frame bytes (zlib's crc32).
uint32_t crc32(const uint8_t* data, std::size_t n);

std::size_t encode(const SensorFrame& f, uint8_t* out);   // returns kSensorFrameSize
std::size_t encode(const CommandFrame& f, uint8_t* out);  // returns kCommandFrameSize
DecodeError decode(const uint8_t* in, std::size_t n, SensorFrame& f);
DecodeError decode(const uint8_t* in, std::size_t n, CommandFrame& f);

// Frame <-> SensorSample fields (measurement, raw counts, validity, e-stop, hw time).
void to_sample(const SensorFrame& f, msg::SensorSample& s);
SensorFrame from_sample(const msg::SensorSample& s, uint32_t sequence);

// Sequence bookkeeping of a receiver: classifies each arriving frame.
enum class Arrival { Next, Gap, Duplicate, Late, First };
struct SequenceTracker {
  bool started = false;
  uint32_t last = 0;
  // Returns the classification; `missing` receives the size of a gap.
  Arrival on_frame(uint32_t seq, uint32_t& missing);
};

// A run of frames all classified Late (behind the newest) but in order among themselves means
// the sender restarted its counter (docs/udp-frames.md): after kResyncRun of them in a row the
// receiver starts a new sequence. Used by the bridge for sensor frames and by the emulator for
// commands.
constexpr uint32_t kResyncRun = 16;
struct RestartDetector {
  uint32_t run = 0;   // consecutive Late frames that are themselves in order
  uint32_t last = 0;  // the newest of them
  // A Late frame `seq`: true when it completes a run of kResyncRun (resynchronise then).
  bool late(uint32_t seq) {
    run = (run > 0 && seq == last + 1) ? run + 1 : 1;
    last = seq;
    return run >= kResyncRun;
  }
  // A frame accepted in order (neither Late nor Duplicate) ends a run.
  void in_order() { run = 0; }
};

// One receiver's sequence bookkeeping: the tracker's verdict with the restart rule applied.
// After a resync the frame is classified afresh (First), so only Late and Duplicate are dropped.
struct FrameSequence {
  SequenceTracker tracker;
  RestartDetector restart;
  struct Verdict {
    Arrival arrival = Arrival::First;
    uint32_t missing = 0;   // frames lost before this one (Gap)
    bool resynced = false;  // the sender restarted its counter; `previous` was its newest before
    uint32_t previous = 0;  // the newest sequence number before this frame
  };
  Verdict on_frame(uint32_t seq) {
    Verdict v;
    v.previous = tracker.last;
    v.arrival = tracker.on_frame(seq, v.missing);
    if (v.arrival == Arrival::Late) {
      if (!restart.late(seq)) return v;
      v.resynced = true;
      tracker = SequenceTracker{};
      v.arrival = tracker.on_frame(seq, v.missing);
    }
    if (v.arrival != Arrival::Duplicate) restart.in_order();
    return v;
  }
};

}  // namespace talus::bridge::udp
