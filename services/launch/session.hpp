#pragma once
// The operator's trial as talus-launch follows it, from the contracts alone: the safety state
// and every interruption (trip, e-stop) with what ended it, each device's loop counts (ticks
// per second, missed deadlines, samples missing, answers applied late) and tracking error in
// the device's own terms. Pure: messages and times come in, the verdict goes out; talus-launch
// wires it to DDS, the tests drive it directly.
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "talus/loop_counts.hpp"
#include "talus/msg.hpp"

namespace talus::launch {

using talus::LoopCounts;

// Tracking error while armed and tracking, per tracked quantity, in display units, in the
// device's own terms: the series-elastic device's heel error [mm]; the cable device's ankle-angle
// error [deg] while the perturbation law (sigma_p) runs, its tension error against T_d [N] while
// the tensioning law (sigma_m) runs (the swing follower's tension is not counted), the time in
// each sub-law, the slack events (the law's own cable_slack while a tension law runs) and two
// per-stride measures of issue 19: the tension band once T_d has settled, and how much of each
// prescribed perturbation the ankle really made.
class TrackingStats {
 public:
  // "After the early-stance transient": T_d (the tensioning reference) has been constant this
  // long (the 30 ms of tests/cable after the law's own ramp).
  static constexpr double kTensionSettleS = 0.03;
  // `period_s`: the time between two ControllerStates (the bridge's tick).
  explicit TrackingStats(double period_s = 0.001) { set_period_s(period_s); }
  void set_period_s(double period_s);
  void on_state(const msg::ControllerState& s, bool armed);
  struct Quantity {
    const char* name = "";  // "heel error", "ankle error (perturbation)", "tension error (tensioning)"
    const char* unit = "";  // "mm", "deg", "N"
    double scale = 1.0;     // SI value x scale = display value
    uint64_t n = 0;
    double sum_sq = 0.0, max_abs = 0.0;
    double window_sum_sq = 0.0;
    uint64_t window_n = 0;
    double rms() const;  // display units, NaN when n == 0
  };
  const std::array<Quantity, 3>& quantities() const { return q_; }  // by msg::TrackedVariable
  uint64_t tracking_samples() const;
  // Samples spent in each sub-law while armed (msg::SubLaw), for the cable device.
  const std::array<uint64_t, 4>& sublaw_samples() const { return sublaw_; }
  // Slack: entries into a slack cable while a tension law (tensioning or swing) ran, and the
  // samples slack during tensioning (the "never slack while tensioning").
  uint64_t slack_events() const { return slack_events_; }
  uint64_t slack_samples_tensioning() const { return slack_tensioning_; }
  // Tensioning once T_d has settled: the largest |T - T_d| / T_d and the share of samples within
  // +-20 % (NaN / 0 before any).
  struct TensionBand {
    uint64_t samples = 0, within_20_percent = 0;
    double max_relative_error = NAN;
  };
  const TensionBand& tension_band() const { return band_; }
  // Each perturbation window (sigma_p) whose prescribed bump began: the achieved peak of q - q_h
  // over the prescribed peak, both once the onset blend is over; the smallest ratio of all.
  struct PerturbationPeaks {
    uint32_t windows = 0;
    double min_ratio = NAN, mean_ratio = NAN;
  };
  const PerturbationPeaks& perturbation_peaks() const { return peaks_; }
  // "tension within +-20 % of T_d in 99.1 % of settled samples (max 23.0 %); perturbation peak
  // >= 84 % of the prescribed in every one of 30 strides (mean 97 %)". Empty for a series-elastic device.
  std::string stride_text() const;
  // Every figure above under a key naming its unit ("heel_error_mm.rms", "sublaw_s.tensioning",
  // "tension_band.max_relative_error", ...), the quantities not tracked left out: talus-sim --json
  // and the recorder's trial_end metadata. `period_s` = the bridge's tick.
  struct Figure {
    std::string key;
    double value;
    bool count = false;  // a number of samples, strides or events
  };
  std::vector<Figure> figures(double period_s) const;
  bool cable() const { return cable_; }  // a cable-law ControllerState was seen
  // "perturbation 25.1 % (7.5 s), tensioning ..., swing ...; slack 0 events" for the summary,
  // `period_s` = the bridge's tick (0: samples instead of seconds). Empty for a series-elastic device.
  std::string sublaw_text(double period_s) const;
  uint32_t strides() const { return strides_; }
  bool fault() const { return fault_; }
  const std::string& fault_text() const { return fault_text_; }
  // RMS of the quantity tracked most recently, since the previous call (status line).
  std::string window_text();

 private:
  std::array<Quantity, 3> q_{{{"heel error", "mm", 1e3},
                              {"ankle error (perturbation)", "deg", 57.29577951308232},
                              {"tension error (tensioning)", "N", 1.0}}};
  void on_cable(const msg::ControllerState& s);
  void close_perturbation_window();
  uint64_t settle_samples_;
  std::array<uint64_t, 4> sublaw_{};
  TensionBand band_;
  double last_reference_n_ = NAN;
  uint64_t settled_for_ = 0;
  PerturbationPeaks peaks_;
  double ratio_sum_ = 0.0;
  bool in_window_ = false;
  double window_prescribed_ = 0.0, window_achieved_ = -INFINITY;
  uint64_t slack_events_ = 0, slack_tensioning_ = 0;
  bool slack_ = false, cable_ = false, seen_ = false;
  int last_tracked_ = 0;
  uint32_t strides_ = 0;
  bool fault_ = false;
  std::string fault_text_;
};

// One stop of the trial: the system left ARMED (or started latched) and why.
struct Interruption {
  double at_s = 0.0;  // seconds since the session began
  msg::SafetyState state = msg::SAFETY_STATE_TRIPPED;
  msg::TripReason reason = msg::TRIP_NONE;
  std::string detail;
  bool from_earlier_run = false;  // latched when the session began
  double reset_at_s = -1.0;       // the operator's reset (DISARMED again), -1 while latched
  double rearmed_at_s = -1.0;     // ARMED again after it
  // An operator e-stop is the operator's decision, and a trip latched before this session
  // began is not this trial's: neither is a failure of the trial (both are listed).
  bool is_failure() const { return reason != msg::TRIP_OPERATOR_ESTOP && !from_earlier_run; }
};

class TrialSession {
 public:
  void on_status(const msg::SafetyStatus& s, double now_s);
  msg::SafetyState state() const { return state_; }
  bool have_status() const { return have_; }
  bool latched() const { return state_ == msg::SAFETY_STATE_TRIPPED || state_ == msg::SAFETY_STATE_ESTOPPED; }
  bool armed() const { return state_ == msg::SAFETY_STATE_ARMED; }
  const std::string& reason_text() const { return reason_text_; }  // SafetyStatus.state_reason
  const std::vector<Interruption>& interruptions() const { return stops_; }
  bool ever_armed() const { return ever_armed_; }
  // New interruptions since the previous call (each is announced once).
  std::vector<Interruption> take_new();

 private:
  bool have_ = false, ever_armed_ = false;
  msg::SafetyState state_ = msg::SAFETY_STATE_BOOT;
  std::string reason_text_;
  std::vector<Interruption> stops_;
  std::size_t announced_ = 0;
};

// What decides `result healthy`.
// What a recording holds of one device's samples beside what the launcher saw of them
// (trial_end's "<sensor_sample topic>.ticks", written when the recorder closes the file).
struct RecordingCoverage {
  std::string recording;        // file name, for the problem text
  std::string device;           // e.g. "left"
  uint64_t launcher_ticks = 0;  // the launcher's own count (LoopCounts::ticks)
  bool closed = false;          // the file has a trial_end
  uint64_t recorded_ticks = 0;  // 0: not one of the device's samples recorded
};
constexpr double kRecordingTolerance = 0.005;  // may hold 0.5 % fewer samples than the launcher saw

struct HealthInputs {
  const TrialSession* session = nullptr;
  std::vector<const LoopCounts*> loops;        // one per device
  std::vector<const TrackingStats*> tracking;  // one per device
  double configured_rate_hz = 0.0;             // 0: not periodic (lockstep), no rate check
  bool expect_tracking = false;                // the manifest arms
  std::vector<std::string> process_problems;   // exits, missing heartbeats, refused requests
  std::vector<RecordingCoverage> recorded;     // per recording and device, when a recorder ran
};
struct Verdict {
  bool healthy = true;
  std::vector<std::string> problems;
};
constexpr double kRateTolerance = 0.005;  // the tick rate must be within 0.5 % of the configured rate
Verdict judge(const HealthInputs& in);

}  // namespace talus::launch
