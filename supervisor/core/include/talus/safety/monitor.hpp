#pragma once
// The supervisor's checks: turns what it observes (samples, commands, heartbeats, DDS status
// events, the event log's health) into the list of conditions violated now, ranked, each a
// Trip with reason, value, limit, time and sample sequence number.
//
// Pure and allocation-free after construction: every input comes in with the time it was
// observed (CLOCK_MONOTONIC ns for ages; CLOCK_REALTIME ns only to stamp trips).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "talus/msg/ActuatorCommand.hpp"
#include "talus/msg/SensorSample.hpp"

#include "talus/safety/params.hpp"
#include "talus/safety/policy.hpp"
#include "talus/safety/thermal.hpp"
#include "talus/safety/trip_list.hpp"

namespace talus::safety {

struct HeartbeatInput {
  msg::ProcessRole role = msg::ROLE_TOOL;
  const char* instance = "";
  uint32_t pid = 0;
  const char* host = "";
  bool healthy = false;
  const char* status_text = "";
  int64_t loop_period_ns = 0;  // Heartbeat.loop.period_ns: 0 for an event-driven (lockstep) loop
};

// Cumulative DDS status counters (bus::EndpointStatus), read each loop.
struct DdsCounters {
  uint64_t heartbeat_liveliness_lost = 0;
  // Writers currently matched to the supervisor's reader of each device's samples and commands
  // (bus::EndpointStatus::matched). One bridge and one controller per device; -1: not known.
  std::array<int32_t, 2> sample_writers{-1, -1};
  std::array<int32_t, 2> command_writers{-1, -1};
  // SafetyStatus writers matched to the supervisor's own status reader that are not its own:
  // a second supervisor, or a peer forging the verdict the bridges and controllers obey.
  int32_t foreign_status_writers = -1;
};

// Checks that must pass before arming, beyond "no condition is violated".
struct PrearmReport {
  bool ok = false;
  std::array<char, 128> first_failure{};  // empty when ok
  void fail(const char* fmt, ...) __attribute__((format(printf, 2, 3)));
};

// Events counted over a sliding window (fixed memory: up to 256 events remembered).
class EventWindow {
 public:
  // `total` is a cumulative counter; every increase since the last call is an event at `now_ns`.
  void update(uint64_t total, int64_t now_ns);
  uint32_t count_within(int64_t now_ns, int64_t window_ns) const;
  int64_t last_event_ns() const { return last_event_ns_; }
  bool any() const { return count_ > 0; }

 private:
  std::array<int64_t, 256> times_{};
  std::size_t head_ = 0, count_ = 0;
  uint64_t last_total_ = 0;
  bool baseline_ = false;
  int64_t last_event_ns_ = 0;
};

// The stuck-sensor detector (params.hpp, StuckSensorParams), on device (hw) time.
class StuckDetector {
 public:
  void update(double watched, double mover, int64_t hw_time_ns, const StuckSensorParams& p);
  bool stuck() const { return stuck_; }
  double unchanged_for_s() const { return unchanged_s_; }
  double travel() const { return travel_; }
  // The watched reading changed within `window_s` of device time before the newest sample.
  bool changed_recently(double window_s) const { return have_ && unchanged_s_ < window_s; }

 private:
  bool have_ = false;
  double watched_ = 0.0;
  double mover_at_change_ = 0.0;
  int64_t changed_hw_ns_ = 0;
  bool stuck_ = false;
  double unchanged_s_ = 0.0;
  double travel_ = 0.0;
};

class Monitor {
 public:
  explicit Monitor(const SupervisorParams& p);

  // A SensorSample from the topic of `device`.
  void on_sample(msg::DeviceId device, const msg::SensorSample& s, int64_t now_ns);
  void on_command(msg::DeviceId device, const msg::ActuatorCommand& c, int64_t now_ns);
  void on_heartbeat(const HeartbeatInput& hb, int64_t now_ns);
  void on_dds(const DdsCounters& c, int64_t now_ns);
  // The event log: `ok` false sets the recorder fault until a later write succeeds.
  void on_log_result(bool ok, const char* what, int64_t now_ns);

  // Every condition violated now, ranked. `warnings` gets readings inside a warning band.
  void evaluate(int64_t now_ns, int64_t real_ns, ConditionList& out, ConditionList& warnings) const;
  // Pre-arm checks given the conditions of the same instant.
  PrearmReport prearm(int64_t now_ns, const ConditionList& conditions) const;
  // Whether a latched cause has cleared, with evidence (a fresh sample showing it is gone). On
  // false `why` says what still holds.
  bool cleared(const Trip& latched, int64_t now_ns, const ConditionList& conditions, char* why,
               std::size_t why_size) const;

  uint64_t last_sample_sequence(msg::DeviceId d) const { return dev_[device_index(d)].sample.sequence_number(); }
  bool has_sample(msg::DeviceId d) const { return dev_[device_index(d)].have_sample; }
  // Whether the bridge of `d` may wait for a verdict on each sample: it ticks in lockstep, or
  // no heartbeat has said yet that its loop is periodic.
  bool bridge_waits_per_sample(msg::DeviceId d) const { return !dev_[device_index(d)].bridge_periodic; }
  // Ankle angle of the newest sample [rad] (converted for the series-elastic device).
  double ankle_angle_rad(msg::DeviceId d) const;
  double thermal_load(msg::DeviceId d) const { return dev_[device_index(d)].thermal.load_fraction(); }
  void set_thermal_load(msg::DeviceId d, double fraction) { dev_[device_index(d)].thermal.reset(fraction); }
  const SupervisorParams& params() const { return p_; }

 private:
  struct DeviceTrack {
    bool configured = false;
    msg::DeviceId id = msg::DEVICE_LEFT;
    msg::DeviceKind kind = msg::DEVICE_KIND_SERIES_ELASTIC;
    const DeviceLimits* lim = nullptr;
    bool have_sample = false;
    msg::SensorSample sample;
    int64_t sample_rx_ns = 0;
    int64_t last_hw_ns = 0;
    bool have_command = false;
    msg::ActuatorCommand command;
    int64_t command_rx_ns = 0;
    WindingThermalModel thermal;
    StuckDetector stuck;
    EventWindow sample_deadlines, command_deadlines;
    uint64_t sample_deadline_misses = 0, command_deadline_misses = 0;  // from arrival gaps (TimingLimits)
    int32_t sample_writers = -1, command_writers = -1;                 // DdsCounters; -1 not known
    // A lockstep bridge ticks when answered, not by the clock: DDS deadlines say nothing then.
    bool bridge_lockstep = false;
    bool bridge_periodic = false;  // its heartbeat said loop period > 0 (not yet known: false)
  };
  struct ProcessTrack {
    RequiredProcess req;
    msg::DeviceId device = msg::DEVICE_LEFT;  // instance "right" -> DEVICE_RIGHT
    bool seen = false;
    int64_t last_rx_ns = 0;
    bool healthy = false;
    std::array<char, 129> status_text{};
  };

  void evaluate_device(const DeviceTrack& t, int64_t now_ns, int64_t real_ns, ConditionList& out,
                       ConditionList& warnings) const;
  // Deadline periods elapsed in an arrival gap (TimingLimits::deadline_ns).
  uint64_t deadline_misses(int64_t gap_ns) const;
  bool sample_fresh(const DeviceTrack& t, int64_t now_ns) const;

  SupervisorParams p_;
  std::array<DeviceTrack, 2> dev_;
  std::vector<ProcessTrack> procs_;  // sized at construction
  EventWindow liveliness_;
  int32_t foreign_status_writers_ = -1;
  bool other_supervisor_ = false;
  int64_t other_supervisor_rx_ns_ = 0;
  uint32_t other_supervisor_pid_ = 0;
  std::array<char, 65> other_supervisor_host_{};
  bool log_failed_ = false;
  int64_t log_failed_ns_ = 0;
  std::array<char, 97> log_error_{};
};

}  // namespace talus::safety
