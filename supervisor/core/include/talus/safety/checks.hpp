#pragma once
// The supervisor's per-device checks, one function per limit family. Each looks at plain values
// (a reading, a limit, an age), adds what it finds violated to `out` (and readings inside a
// warning band to `warnings`), and nothing else: pure, allocation-free, no state. The Monitor
// (monitor.hpp) keeps the state (newest sample and command, thermal model, stuck detector,
// DDS counters) and calls them in this order for each configured device (evaluate_device).
// What each limit means and how it clears: docs/safety.md and policy.hpp.
#include <cstdint>

#include "talus/msg/ActuatorCommand.hpp"
#include "talus/msg/SensorSample.hpp"

#include "talus/safety/params.hpp"
#include "talus/safety/thermal.hpp"
#include "talus/safety/trip_list.hpp"

namespace talus::safety {

constexpr double kRadToDeg = 180.0 / M_PI;
inline double seconds_of(int64_t ns) { return static_cast<double>(ns) * 1e-9; }

// Where a check's trips are reported: device, its label in texts, CLOCK_REALTIME stamp and the
// sample sequence number the verdict covers.
struct CheckSite {
  msg::DeviceId device = msg::DEVICE_LEFT;
  const char* label = "";  // device_label(device)
  int64_t real_ns = 0;
  uint64_t seq = 0;
};

// --- the newest sample
// Hardware e-stop line of the bridge.
void check_hardware_estop(const msg::SensorSample& s, const CheckSite& at, ConditionList& out);
// A non-finite field (truth included when present), a sample of another device or kind on this
// device's topic, or an invalid channel the limits need. True if the sample is usable for the
// limit checks below; false after adding one TRIP_NON_FINITE.
bool check_sample_valid(const msg::SensorSample& s, msg::DeviceId device, msg::DeviceKind kind, const CheckSite& at,
                        ConditionList& out);
// Staleness: `have` false (nothing received yet) or the newest sample older than the limit.
void check_sample_age(bool have, int64_t age_ns, const TimingLimits& T, const CheckSite& at, ConditionList& out);
// Ankle angle against [min, max] (trip) and the warning band inside it (warning).
void check_ankle_angle(double theta_rad, const AnkleAngleLimits& a, const CheckSite& at, ConditionList& out,
                       ConditionList& warnings);
void check_ankle_velocity(double omega_radps, double max_radps, const CheckSite& at, ConditionList& out);
// Series-elastic: spring beyond its mechanical limit, or the potentiometer at the end of its range.
void check_spring_deflection(double xs_m, const DeviceLimits& L, const CheckSite& at, ConditionList& out);
// Series-elastic: ball-screw nut outside its travel.
void check_transmission_travel(double x1_m, const DeviceLimits& L, const CheckSite& at, ConditionList& out);
// Cable device: |tension| beyond its limit (slack is the controller's concern, not a trip).
void check_cable_tension(double tension_n, const DeviceLimits& L, const CheckSite& at, ConditionList& out);
// Measured current: instantaneous peak, and the winding's I^2 t model over its limit.
void check_motor_current_peak(double current_a, const DeviceLimits& L, const CheckSite& at, ConditionList& out);
void check_winding_thermal(const WindingThermalModel& thermal, const CheckSite& at, ConditionList& out);
// The stuck-sensor detector's verdict (monitor.hpp, StuckDetector) as a condition.
void check_stuck_sensor(bool stuck, double unchanged_for_s, double travel, msg::DeviceKind kind,
                        const StuckSensorParams& p, const CheckSite& at, ConditionList& out);

// --- the newest command (at.seq: the sample it answers)
// Non-finite fields, a command for another device, commanded current beyond its limit,
// MODE_FAULT.
void check_command(const msg::ActuatorCommand& c, const DeviceLimits& L, const CheckSite& at, ConditionList& out);
// `have` false (none yet), older than the limit, or answering a sample too far behind the newest
// (`newest_sample_seq`, 0 when no sample has arrived).
void check_command_age(bool have, int64_t age_ns, uint64_t answers_seq, bool have_sample, uint64_t newest_sample_seq,
                       const TimingLimits& T, const CheckSite& at, ConditionList& out);

// --- DDS status of the device's topics
// Deadline misses of samples / commands within the window (skipped for a lockstep bridge, which
// ticks when answered, not by the clock).
void check_deadline_misses(uint32_t sample_misses, uint32_t command_misses, bool bridge_lockstep, const TimingLimits& T,
                           const CheckSite& at, ConditionList& out);
// More than one writer of the device's samples (two bridges) or commands (two controllers);
// -1: not known.
void check_duplicate_publishers(int32_t sample_writers, int32_t command_writers, const CheckSite& at,
                                ConditionList& out);

}  // namespace talus::safety
