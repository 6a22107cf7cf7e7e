#pragma once
// Everything the page shows, built from the contract messages as they arrive and turned into
// the JSON frames of the page protocol (docs/dashboard.md). No DDS entities, no sockets, no
// clocks: the process feeds messages with their reception time and asks for frames. Not
// thread-safe: the process guards it with one mutex, held only for these short calls.
#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <ControllerState.h>
#include <Heartbeat.h>
#include <OperatorRequest.h>
#include <SafetyStatus.h>
#include <SensorSample.h>

#include "talus/dashboard/health.hpp"
#include "talus/dashboard/minmax_decimator.hpp"

namespace talus::dashboard {

struct ModelParams {
  int64_t column_ns = 10'000'000;           // one plot column (10 ms = 10 samples at 1 kHz)
  std::size_t window_columns = 1000;        // live window = column_ns * window_columns (10 s)
  int64_t stale_ns = 500'000'000;           // heartbeat age that turns a process red
  int64_t forget_ns = 60'000'000'000;       // a process silent this long leaves the table
  int64_t max_clock_offset_ns = 5'000'000;  // a sender's clock further off is flagged
  std::size_t event_history = 200;
};

// The plotted series of one device, in this order (the page knows them by name).
enum Series : std::size_t {
  S_REFERENCE,
  S_MEASURED,
  S_ERROR,
  S_GAIT_PHASE,
  S_SUBLAW,
  S_CURRENT_COMMAND,  // ControllerState
  S_MOTOR_CURRENT,
  S_APPLIED_CURRENT,
  S_SPRING_DEFLECTION,
  S_CABLE_TENSION,
  S_ANKLE_ANGLE,  // SensorSample
  S_COUNT
};
const char* series_name(std::size_t s);

class LiveModel {
 public:
  explicit LiveModel(ModelParams p);

  void on_sample(const msg::SensorSample& s);
  void on_state(const msg::ControllerState& s);
  void on_status(const msg::SafetyStatus& s, const std::string& writer_host);
  void on_event(const msg::SafetyEvent& e);
  void on_request(const msg::OperatorRequest& r);  // anyone's: names the operator of a response
  void on_response(const msg::OperatorResponse& r);
  void on_heartbeat(const msg::Heartbeat& h, int64_t now_mono_ns, int64_t now_real_ns = 0);

  // New plot columns since the last call (closing columns older than `now_real_ns`), or "" when
  // there are none. {"t":"plot","d":{"left":{"reference":[[t_s,min,max],...],...}}}
  std::string plot_frame(int64_t now_real_ns);
  // {"t":"status",...}: the newest SafetyStatus; "" before the first one.
  std::string status_frame() const;
  bool status_changed_since_last_frame();  // new state or new latched trips since last asked
  // {"t":"health","rows":[...]}
  std::string health_frame(int64_t now_mono_ns);
  // {"t":"event",...} frames that arrived since the last call.
  std::vector<std::string> take_event_frames();
  // Everything a newly connected page needs: event history, the last window of plot columns.
  // snapshot() copies it (cheap, under the process's mutex); render() turns the copy into
  // {"t":"snapshot",...} outside the mutex, so a hundred connecting pages never hold up the
  // DDS thread.
  struct Snapshot {
    double column_s = 0, window_s = 0;
    std::vector<std::string> events;
    std::array<bool, 2> seen{};
    std::array<std::array<std::vector<Column>, S_COUNT>, 2> history;
  };
  Snapshot snapshot() const;
  static std::string render(const Snapshot& s);
  std::string snapshot_frame(int64_t now_mono_ns) const {
    (void)now_mono_ns;
    return render(snapshot());
  }

  bool have_status() const { return have_status_; }
  msg::SafetyState state() const { return status_.state(); }
  uint64_t samples_seen() const { return samples_; }

 private:
  struct DeviceSeries {
    bool seen = false;
    msg::DeviceKind kind = msg::DEVICE_KIND_SERIES_ELASTIC;
    msg::TrackedVariable tracked = msg::TRACKED_HEEL_POSITION_M;
    msg::ControlLaw law = msg::LAW_NONE;
    msg::ControlMode mode = msg::MODE_ZERO_OUTPUT;
    msg::OutputGate gate = msg::GATE_NO_COMMAND;
    double applied_a = 0;
    uint64_t last_seq = 0, gaps = 0;
    std::string fault;
    std::vector<std::unique_ptr<MinMaxDecimator>> dec;
    std::vector<std::deque<Column>> history;
  };
  std::string event_json(const std::string& kind, int64_t time_ns, const std::string& body) const;
  DeviceSeries& dev(msg::DeviceId d);

  ModelParams p_;
  std::array<DeviceSeries, 2> devices_;
  bool have_status_ = false;
  msg::SafetyStatus status_;
  std::string status_host_;
  msg::SafetyState last_framed_state_ = msg::SAFETY_STATE_BOOT;
  std::size_t last_framed_latched_ = 0;
  uint64_t last_framed_seq_ = 0;
  bool framed_once_ = false;
  HealthTable health_;
  std::deque<std::string> events_;  // history (JSON objects), newest last
  std::vector<std::string> new_events_;
  struct RequestSeen {
    uint64_t id;
    std::string origin, operator_id;
  };
  std::deque<RequestSeen> requests_;  // recent requests, to name a response's operator
  uint64_t samples_ = 0;
  std::vector<Column> scratch_;
};

}  // namespace talus::dashboard
