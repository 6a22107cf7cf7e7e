#include "node.hpp"

#include <unistd.h>

#include <array>
#include <cstring>
#include <deque>

#include <spdlog/spdlog.h>

#include "talus/clock.hpp"
#include "talus/heartbeat.hpp"
#include "talus/origin.hpp"
#include "talus/process.hpp"
#include "talus/safety/names.hpp"
#include "talus/safety/requests.hpp"
#include "talus/safety/status_pacer.hpp"

namespace talus::supervisor {
namespace {

using nlohmann::json;
namespace fdds = eprosima::fastdds::dds;
using safety::Decision;
using safety::Transition;
using safety::TransitionList;

constexpr std::size_t kDedupDepth = 64;  // answered requests remembered (retransmissions)

template <typename T>
void attach(fdds::WaitSet& ws, bus::Reader<T>& r) {
  ws.attach_condition(r.native()->get_statuscondition());
}

}  // namespace

struct SupervisorNode::Impl {
  const SystemConfig& sys;
  const SafetyConfig& cfg;
  EventLog& log;
  safety::Supervisor sup;
  bus::Participant participant;
  std::array<std::unique_ptr<bus::Reader<msg::SensorSample>>, 2> samples;
  std::array<std::unique_ptr<bus::Reader<msg::ActuatorCommand>>, 2> commands;
  std::unique_ptr<bus::Reader<msg::Heartbeat>> heartbeats;
  std::unique_ptr<bus::Reader<msg::OperatorRequest>> requests;
  std::unique_ptr<bus::Reader<msg::SafetyStatus>> status_watch;  // who else writes the verdict
  std::unique_ptr<bus::Writer<msg::SafetyStatus>> status_writer;
  std::unique_ptr<bus::Writer<msg::SafetyEvent>> event_writer;
  std::unique_ptr<bus::Writer<msg::OperatorResponse>> response_writer;
  HeartbeatPublisher heartbeat;
  fdds::WaitSet waitset;

  msg::SafetyStatus status;
  msg::SensorSample sample;
  msg::ActuatorCommand command;
  msg::Heartbeat hb_in;
  msg::OperatorRequest request;
  TransitionList transitions;
  safety::StatusPacer pacer;
  uint64_t status_seq = 0, event_seq = 0, cycles = 0;
  int64_t period_ns;
  LatencyHistogram verdict_latency;  // sample publish -> status publish (same host clocks)
  safety::ConditionList known_warnings;
  std::array<std::array<int64_t, 2>, 32> warning_logged_ns{};
  std::deque<msg::OperatorResponse> answered;  // bounded at kDedupDepth
  std::vector<msg::Trip> trip_pool;
  std::vector<uint32_t> local_addresses = local_ipv4_addresses();
  uint32_t pid = static_cast<uint32_t>(getpid());

  Impl(const SystemConfig& s, const SafetyConfig& c, EventLog& l)
      : sys(s),
        cfg(c),
        log(l),
        sup(c.params),
        participant(s, "talus-supervisor"),
        heartbeat(participant, msg::ROLE_SUPERVISOR, "main"),
        period_ns(static_cast<int64_t>(1e9 / c.tick_hz)) {
    for (const auto& d : sys.devices) {
      const int i = safety::device_index(d.id);
      samples[i] = participant.reader(topics::sensor_sample(d.id));
      commands[i] = participant.reader(topics::actuator_command(d.id));
      attach(waitset, *samples[i]);
      attach(waitset, *commands[i]);
    }
    heartbeats = participant.reader(topics::heartbeat());
    requests = participant.reader(topics::operator_request());
    attach(waitset, *heartbeats);
    attach(waitset, *requests);
    status_writer = participant.writer(topics::safety_status());
    status_watch = participant.reader(topics::safety_status());  // matched only: never taken
    event_writer = participant.writer(topics::safety_event());
    response_writer = participant.writer(topics::operator_response());
    status.active_trips().reserve(16);
    status.latched_trips().reserve(16);
    trip_pool.resize(16);  // default-constructed once: generated types register type objects then
    fill_limits();
  }

  ~Impl() {
    for (auto& r : samples)
      if (r) waitset.detach_condition(r->native()->get_statuscondition());
    for (auto& r : commands)
      if (r) waitset.detach_condition(r->native()->get_statuscondition());
    waitset.detach_condition(heartbeats->native()->get_statuscondition());
    waitset.detach_condition(requests->native()->get_statuscondition());
  }

  // The limits of the first device (SafetyStatus carries one set).
  void fill_limits() {
    const auto& d = sys.devices.front();
    const auto& L = cfg.params.limits_for(d.kind);
    auto& l = status.limits();
    l.ankle_angle_min_rad(L.ankle.min_rad);
    l.ankle_angle_max_rad(L.ankle.max_rad);
    l.ankle_angle_warn_band_rad(L.ankle.warn_band_rad);
    l.ankle_velocity_max_radps(L.ankle_velocity_max_radps);
    l.motor_current_peak_a(L.motor_current_peak_a);
    l.motor_current_continuous_a(L.thermal.nominal_current_a * std::sqrt(L.thermal.trip_fraction));
    l.commanded_current_max_a(L.commanded_current_max_a);
    l.spring_deflection_max_m(std::min(L.spring_deflection_max_m, L.spring_sensor_range_m));
    l.cable_tension_max_n(L.cable_tension_max_n);
    l.transmission_min_m(L.transmission_min_m);
    l.transmission_max_m(L.transmission_max_m);
    const auto& T = cfg.params.timing;
    l.sample_stale_s(T.sample_stale_ns * 1e-9);
    l.command_stale_s(T.command_stale_ns * 1e-9);
    l.heartbeat_timeout_s(T.heartbeat_timeout_ns * 1e-9);
  }

  // ------------------------------------------------------------ publication

  void publish_status() {
    status.sequence_number(++status_seq);
    status.publish_time_ns(realtime_ns());
    const auto& m = sup.machine();
    status.state(m.state);
    status.motion_permitted(m.state == msg::SAFETY_STATE_ARMED);
    status.prearm_ok(sup.prearm().ok);
    fill_trips(status.active_trips(), sup.conditions().begin(), sup.conditions().end());
    fill_trips(status.latched_trips(), m.latched.begin(), m.latched.end());
    status.evaluated_sample_sequence_number(sup.evaluated());
    status.armed_by(m.state == msg::SAFETY_STATE_ARMED ? m.armed_by.data() : "");
    char reason[129];
    sup.state_reason(reason, sizeof(reason));
    status.state_reason(reason);
    status_writer->write(status);
    pacer.published(safety::digest_of(sup));
  }

  static void to_msg(const safety::Trip& t, msg::Trip& out) {
    out.reason(t.reason);
    out.device_id(t.device_id);
    out.value(t.value);
    out.limit(t.limit);
    out.time_ns(t.time_ns);
    out.sample_sequence_number(t.sample_sequence_number);
    out.detail(t.detail.data());
  }

  // Copies up to 16 trips into a message sequence without constructing message objects.
  void fill_trips(std::vector<msg::Trip>& seq, const safety::Trip* b, const safety::Trip* e) {
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(e - b), trip_pool.size());
    for (std::size_t i = 0; i < n; ++i) to_msg(b[i], trip_pool[i]);
    seq.assign(trip_pool.begin(), trip_pool.begin() + static_cast<std::ptrdiff_t>(n));
  }

  json record(const char* kind) const {
    const auto& m = sup.machine();
    return json{{"kind", kind},
                {"time_ns", realtime_ns()},
                {"pid", pid},
                {"state", safety::state_name(m.state)},
                {"latched", latched_to_json(m.latched)}};
  }

  static json transition_json(const Transition& t) {
    return json{{"from", safety::state_name(t.from)}, {"to", safety::state_name(t.to)},
                {"cause", trip_to_json(t.cause)},     {"operator", t.operator_id.data()},
                {"reason", t.reason.data()},          {"latched_only", t.latched_only}};
  }

  static json request_json(const safety::OperatorInput& r) {
    return json{{"request_id", r.request_id}, {"origin", r.origin},
                {"operator", r.operator_id},  {"command", safety::command_name(r.command)},
                {"reason", r.reason},         {"publish_time_ns", r.publish_time_ns}};
  }

  // Appends; a failure becomes the RECORDER_FAULT condition (evaluated by the caller).
  bool write_log(const json& rec, bool durable = true) {
    const bool ok = append_log(rec, durable);
    sup.on_log_result(ok, ok ? "" : log.error().c_str(), monotonic_ns());
    return ok;
  }
  bool append_log(const json& rec, bool durable) {
    const bool ok = log.append(rec, durable);
    if (!ok) spdlog::error("event log: {}", log.error());
    return ok;
  }

  // The request protocol's event sink (talus/safety/requests.hpp): its records as JSON lines.
  struct RequestLog final : safety::EventSink {
    Impl& n;
    explicit RequestLog(Impl& i) : n(i) {}
    bool write(const safety::RequestRecord& r) override {
      const bool transition = r.kind == safety::RequestRecord::Kind::Transition;
      json rec{{"kind", transition ? "transition" : "request"},
               {"time_ns", r.time_ns},
               {"pid", n.pid},
               {"state", safety::state_name(r.state->state)},
               {"latched", latched_to_json(r.state->latched)},
               {"request", request_json(*r.request)}};
      if (transition) {
        rec["transition"] = transition_json(*r.transition);
      } else {
        rec["accepted"] = r.accepted;
        rec["response"] = r.response;
      }
      return n.append_log(rec, /*durable=*/true);
    }
    const char* error() const override { return n.log.error().c_str(); }
  };
  // What the node does around a request: its clocks, evaluation, inputs and publications.
  struct RequestHost final : safety::RequestHost {
    Impl& n;
    explicit RequestHost(Impl& i) : n(i) {}
    int64_t monotonic_ns() override { return talus::monotonic_ns(); }
    int64_t realtime_ns() override { return talus::realtime_ns(); }
    void evaluate(bool publish) override { n.evaluate_and_handle(publish); }
    void take_inputs() override { n.drain_inputs(); }
    void publish_status() override { n.publish_status(); }
    void announce(const Transition& t) override { n.announce(t); }
    void publish_event(const Transition& t) override { n.publish_event(t); }
  };

  void publish_event(const Transition& t) {
    msg::SafetyEvent e;
    e.sequence_number(++event_seq);
    e.time_ns(realtime_ns());
    e.from_state(t.from);
    e.to_state(t.to);
    to_msg(t.cause, e.cause());
    e.operator_id(t.operator_id.data());
    e.reason(t.reason.data());
    event_writer->write(e);
  }

  void announce(const Transition& t) {
    if (t.latched_only) {
      spdlog::warn("{} also latched: {}", safety::state_name(t.to), t.reason.data());
    } else if (t.to == msg::SAFETY_STATE_TRIPPED || t.to == msg::SAFETY_STATE_ESTOPPED) {
      spdlog::error("{} -> {}: {}", safety::state_name(t.from), safety::state_name(t.to), t.reason.data());
    } else {
      spdlog::info("{} -> {}: {}", safety::state_name(t.from), safety::state_name(t.to), t.reason.data());
    }
  }

  // Automatic transitions are committed already (restrictive): publish first, log after.
  // A log failure is itself a condition, so re-evaluate until nothing new happens.
  enum class Publish { Always, OnChange, SampleVerdict };
  void evaluate_and_handle(bool publish_always) {
    evaluate_and_handle(publish_always ? Publish::Always : Publish::OnChange);
  }
  void evaluate_and_handle(Publish when, bool bridge_waits_per_sample = true) {
    const int64_t now = monotonic_ns();
    sup.evaluate(now, realtime_ns(), transitions);
    bool publish = when == Publish::Always || transitions.size;
    if (when == Publish::SampleVerdict && !publish)
      publish = pacer.sample_verdict_due(safety::digest_of(sup), bridge_waits_per_sample);
    if (publish) publish_status();
    for (int round = 0; round < 4 && transitions.size; ++round) {
      const TransitionList done = transitions;
      bool log_failed = false;
      for (const auto& t : done) {
        announce(t);
        json rec = record("transition");
        rec["transition"] = transition_json(t);
        log_failed |= !write_log(rec);
        publish_event(t);
      }
      if (!log_failed) break;
      sup.evaluate(monotonic_ns(), realtime_ns(), transitions);
      if (transitions.size) publish_status();
    }
    note_warnings();
  }

  // A warning is logged when it appears, at most every 5 s per reason and device (a reading
  // hovering at the band's edge must not flood the log).
  void note_warnings() {
    const int64_t now = monotonic_ns();
    for (const auto& w : sup.warnings()) {
      if (known_warnings.contains(w.reason, w.device_id)) continue;
      int64_t& last = warning_logged_ns[static_cast<int>(w.reason) % 32][safety::device_index(w.device_id)];
      if (last != 0 && now - last < 5'000'000'000) continue;
      last = now;
      spdlog::warn("warning: {}", w.detail.data());
      json rec = record("warning");
      rec["warning"] = trip_to_json(w);
      write_log(rec, /*durable=*/false);
    }
    known_warnings = sup.warnings();
  }

  // ------------------------------------------------------------ inputs

  void drain_heartbeats(int64_t now) {
    while (heartbeats->take(hb_in)) {
      safety::HeartbeatInput in;
      in.role = hb_in.role();
      in.instance = hb_in.instance().c_str();
      in.pid = hb_in.pid();
      in.host = hb_in.host().c_str();
      in.healthy = hb_in.healthy();
      in.status_text = hb_in.status_text().c_str();
      in.loop_period_ns = hb_in.loop().period_ns();
      sup.on_heartbeat(in, now);
    }
  }

  void feed_dds_counters(int64_t now) {
    safety::DdsCounters c;
    c.heartbeat_liveliness_lost = heartbeats->status().liveliness_lost.load();
    c.foreign_status_writers = status_watch->matched_writers().others_than(status_writer->id());
    for (int i = 0; i < 2; ++i) {
      if (samples[i]) c.sample_writers[i] = samples[i]->status().matched.load();
      if (commands[i]) c.command_writers[i] = commands[i]->status().matched.load();
    }
    sup.on_dds(c, now);
  }

  // Every command is checked as it arrives (a single NaN must not hide behind the next one).
  void drain_commands() {
    for (int i = 0; i < 2; ++i) {
      if (!commands[i]) continue;
      const msg::DeviceId d = i == 0 ? msg::DEVICE_LEFT : msg::DEVICE_RIGHT;
      while (commands[i]->take(command)) {
        sup.on_command(d, command, monotonic_ns());
        evaluate_and_handle(false);
      }
    }
  }

  // Every sample is evaluated as it arrives; its verdict is published at once when it changes
  // anything or a bridge waits for it, else with the next tick (safety::StatusPacer).
  void drain_samples() {
    for (int i = 0; i < 2; ++i) {
      if (!samples[i]) continue;
      const msg::DeviceId d = i == 0 ? msg::DEVICE_LEFT : msg::DEVICE_RIGHT;
      while (samples[i]->take(sample)) {
        sup.on_sample(d, sample, monotonic_ns());
        sup.mark_evaluated(d);
        const uint64_t before = status_seq;
        evaluate_and_handle(Publish::SampleVerdict, sup.monitor().bridge_waits_per_sample(d));
        if (status_seq != before) verdict_latency.record(status.publish_time_ns() - sample.publish_time_ns());
      }
    }
  }

  // ------------------------------------------------------------ operator requests

  void respond(const msg::OperatorRequest& r, bool accepted, msg::SafetyState resulting, const std::string& reason) {
    msg::OperatorResponse resp;
    resp.request_id(r.request_id());
    resp.origin(r.origin());
    resp.publish_time_ns(realtime_ns());
    resp.command(r.command());
    resp.accepted(accepted);
    resp.resulting_state(resulting);
    resp.reason(reason.substr(0, 128));
    response_writer->write(resp);
    answered.push_back(resp);
    if (answered.size() > kDedupDepth) answered.pop_front();
    spdlog::info("{} from {} ({}): {} - {}", safety::command_name(r.command()), r.operator_id().c_str(),
                 r.origin().c_str(), accepted ? "accepted" : "REFUSED", reason);
  }

  bool retransmission(const msg::OperatorRequest& r) {
    for (const auto& a : answered) {
      if (a.request_id() == r.request_id() && a.origin() == r.origin()) {
        response_writer->write(a);  // same answer again; the request is not re-applied
        return true;
      }
    }
    return false;
  }

  // ARM, RESET and SELECT_LAW only from an allowed origin (safety.yaml operator_requests):
  // empty when allowed, else why not. ESTOP and DISARM make things safer: accepted from anyone.
  std::string origin_refusal(const msg::OperatorRequest& r, const WriterId& writer) {
    if (r.command() == msg::OPERATOR_ESTOP || r.command() == msg::OPERATOR_DISARM) return {};
    bus::PeerInfo peer;
    if (!participant.peer_of(writer, peer)) {
      return std::string(safety::command_name(r.command())) + " refused: the requesting participant is not (yet) known";
    }
    if (origin_allowed(cfg.operator_origins, peer.ipv4, local_addresses, peer.shared_memory)) return {};
    local_addresses = local_ipv4_addresses();  // interfaces may have changed since the start
    if (origin_allowed(cfg.operator_origins, peer.ipv4, local_addresses, peer.shared_memory)) return {};
    std::string at;
    for (uint32_t a : peer.ipv4) at += (at.empty() ? "" : ",") + ipv4_text(a);
    std::string rules;
    for (const auto& x : cfg.operator_origins.rules) rules += (rules.empty() ? "" : ",") + x;
    return std::string(safety::command_name(r.command())) + " refused: origin " + (at.empty() ? "(no IPv4)" : at) +
           " not in allowed_origins [" + rules + "]";
  }

  void handle_request(const msg::OperatorRequest& r, const WriterId& writer) {
    if (retransmission(r)) return;
    safety::OperatorInput in;
    in.command = r.command();
    in.request_id = r.request_id();
    in.publish_time_ns = r.publish_time_ns();
    in.operator_id = r.operator_id().c_str();
    in.origin = r.origin().c_str();
    in.reason = r.reason().c_str();
    RequestLog sink(*this);
    RequestHost around(*this);
    const std::string why = origin_refusal(r, writer);
    const safety::RequestResult res = why.empty() ? safety::handle_request(sup, in, sink, around)
                                                  : safety::refuse_request(sup, in, why.c_str(), sink, around);
    respond(r, res.accepted, res.resulting, res.reason.data());
  }

  void drain_inputs() {
    feed_dds_counters(monotonic_ns());
    drain_heartbeats(monotonic_ns());
    drain_commands();
    drain_samples();
  }

  void drain_requests() {
    bus::SampleMeta meta;
    while (requests->take(request, &meta)) handle_request(request, meta.writer);
  }

  // ------------------------------------------------------------ heartbeat, loop

  void maybe_heartbeat() {
    if (!heartbeat.due()) return;
    char reason[129];
    sup.state_reason(reason, sizeof(reason));
    heartbeat.tick(!sup.conditions().find(msg::TRIP_RECORDER_FAULT),
                   std::string(safety::state_name(sup.state())) + ": " + reason, cycles, nullptr, &verdict_latency,
                   period_ns);
  }

  int run() {
    int64_t next_tick = monotonic_ns();
    fdds::ConditionSeq active;
    while (!shutdown_requested()) {
      const int64_t now = monotonic_ns();
      if (now < next_tick) {
        const int64_t left = std::min<int64_t>(next_tick - now, 20'000'000);
        waitset.wait(active, eprosima::fastrtps::Duration_t(0, static_cast<uint32_t>(left)));
      }
      drain_inputs();
      drain_requests();
      const int64_t t = monotonic_ns();
      if (t >= next_tick) {
        ++cycles;
        evaluate_and_handle(true);
        maybe_heartbeat();
        next_tick += period_ns;
        if (next_tick < t) next_tick = t + period_ns;  // late: do not run ticks back to back
      }
    }
    shutdown();
    return 0;
  }

  void shutdown() {
    if (sup.state() == msg::SAFETY_STATE_ARMED) {
      safety::OperatorInput in;
      in.command = msg::OPERATOR_DISARM;
      in.operator_id = "talus-supervisor";
      in.reason = "supervisor shutting down";
      const Decision d = sup.decide(in, monotonic_ns(), realtime_ns());
      sup.commit(d, realtime_ns());
      publish_status();
      announce(d.transition);
      json rec = record("transition");
      rec["transition"] = transition_json(d.transition);
      write_log(rec);
      publish_event(d.transition);
    }
    json stop = record("stop");
    stop["thermal"] = json{{"left", sup.monitor().thermal_load(msg::DEVICE_LEFT)},
                           {"right", sup.monitor().thermal_load(msg::DEVICE_RIGHT)}};
    write_log(stop);
    publish_status();
    spdlog::info(
        "stopped in {}; verdict latency p50 {:.0f} us, p99 {:.0f} us, max {:.0f} us; sample verdicts {} at once, {} "
        "with the next tick",
        safety::state_name(sup.state()), verdict_latency.percentile(50) * 1e-3, verdict_latency.percentile(99) * 1e-3,
        verdict_latency.max() * 1e-3, pacer.sample_verdicts_at_once(), pacer.sample_verdicts_deferred());
  }
};

SupervisorNode::SupervisorNode(const SystemConfig& sys, const SafetyConfig& cfg, EventLog& log,
                               const RestoreResult& restored)
    : impl_(std::make_unique<Impl>(sys, cfg, log)) {
  auto& i = *impl_;
  spdlog::info("event log {}: {}", log.path(), restored.note);
  const Transition t = i.sup.start(restored.restored, realtime_ns());
  i.announce(t);
  json rec = i.record("transition");
  rec["transition"] = Impl::transition_json(t);
  i.write_log(rec);
  i.publish_event(t);
  i.evaluate_and_handle(true);
}

SupervisorNode::~SupervisorNode() = default;

int SupervisorNode::run() { return impl_->run(); }

}  // namespace talus::supervisor
