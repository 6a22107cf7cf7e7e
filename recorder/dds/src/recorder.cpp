#include "talus/record/recorder.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <fastrtps/config.h>
#include <spdlog/spdlog.h>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

#include "session.hpp"
#include "talus/bus.hpp"
#include "talus/clock.hpp"
#include "talus/enum_names.hpp"
#include "talus/heartbeat.hpp"
#include "talus/loop_counts.hpp"
#include "talus/mcap/contracts.hpp"
#include "talus/mcap/writer.hpp"
#include "talus/process.hpp"
#include "talus/record/raw_type.hpp"
#include "talus/record/reorder.hpp"
#include "talus/topics.hpp"
#include "talus/wire.hpp"

namespace talus::record {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

std::string iso8601_utc(int64_t ns) {
  const time_t s = static_cast<time_t>(ns / 1'000'000'000);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char b[64];
  std::snprintf(b, sizeof b, "%04d-%02d-%02dT%02d:%02d:%02d.%09lldZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<long long>(ns % 1'000'000'000));
  return b;
}

std::string default_trial_name(const TrialInfo& t, int64_t ns) {
  std::string n = t.name;
  if (n.empty()) {
    const time_t s = static_cast<time_t>(ns / 1'000'000'000);
    std::tm tm{};
    gmtime_r(&s, &tm);
    char b[32];
    std::strftime(b, sizeof b, "%Y%m%d-%H%M%S", &tm);
    n = (t.subject_id.empty() ? std::string("trial") : t.subject_id) + "_" + b;
  }
  for (char& c : n) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  }
  return n;
}

namespace {

int64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t) {
  return static_cast<int64_t>(t.seconds()) * 1'000'000'000 + static_cast<int64_t>(t.nanosec());
}

const char* bool_text(bool b) { return b ? "true" : "false"; }

class LostListener : public fdds::DataReaderListener {
 public:
  void on_sample_lost(fdds::DataReader*, const fdds::SampleLostStatus& s) override {
    lost = static_cast<uint64_t>(s.total_count);
  }
  std::atomic<uint64_t> lost{0};
};

// A received sample waiting in a WriterReorder.
struct Pending {
  int64_t log_time, publish_time;
  std::vector<uint8_t> bytes;
};
using Reorder = WriterReorder<Pending>;
constexpr int64_t kReorderHoldNs = 300'000'000;  // > a reliable repair round trip; bounds the delay
constexpr std::size_t kReorderCapacity = 2000;   // 2 s at 1 kHz: more than a writer's 1000-deep history

struct Buffered {
  std::size_t topic;
  uint32_t sequence;
  uint64_t log_time, publish_time;
  std::vector<uint8_t> bytes;
};

const char* state_name(msg::SafetyState s) {
  switch (s) {
    case msg::SAFETY_STATE_BOOT:
      return "BOOT";
    case msg::SAFETY_STATE_DISARMED:
      return "DISARMED";
    case msg::SAFETY_STATE_ARMED:
      return "ARMED";
    case msg::SAFETY_STATE_TRIPPED:
      return "TRIPPED";
    case msg::SAFETY_STATE_ESTOPPED:
      return "ESTOPPED";
  }
  return "?";
}

bool is_latched(msg::SafetyState s) { return s == msg::SAFETY_STATE_TRIPPED || s == msg::SAFETY_STATE_ESTOPPED; }

}  // namespace

struct Recorder::Impl {
  struct TopicState {
    topics::TopicInfo info;
    fdds::Topic* topic = nullptr;
    fdds::DataReader* reader = nullptr;
    std::unique_ptr<LostListener> listener;
    int channel = -1;
    TopicCounters c;
    // Gaps are counted per writer: a restarted process, or (a misconfiguration) two processes
    // publishing one device's topic at once, is a second sequence, not a gap.
    std::map<std::array<uint8_t, 16>, uint64_t> rtps_last;
    std::map<std::pair<std::array<uint8_t, 16>, std::string>, uint64_t> app_last;
    // Reliable topics: each writer's samples are written in sequence order (reorder.hpp).
    bool reliable = false;
    std::map<std::array<uint8_t, 16>, Reorder> reorder;
    LoopCounts loop;  // sensor_sample topics: the bridge's loop, as talus-launch reports it
    // controller_state topics: the tracking error in the device's terms, as talus-launch reports it.
    launch::TrackingStats tracking;
    bool tracked = false;
    std::size_t device = 0;  // msg::DeviceId of a controller_state topic
  };

  Impl(const SystemConfig& sys_, RecorderOptions o) : sys(sys_), opts(std::move(o)), participant(sys_, "talus-record") {
    // Both devices always: a device that is switched on later is recorded from its first sample.
    for (const auto& ti : topics::all({msg::DEVICE_LEFT, msg::DEVICE_RIGHT})) {
      if (!registered.count(ti.type_name)) {
        participant.register_type_support(
            fdds::TypeSupport(new RawType(ti.type_name, max_serialized_size(ti.type_name))));
        registered.insert(ti.type_name);
      }
      auto t = std::make_unique<TopicState>();
      t->info = ti;
      t->topic = participant.topic(ti.name, ti.type_name);
      t->listener = std::make_unique<LostListener>();
      const std::string profile = std::string(qos_class_name(ti.qos)) + ".record";
      fdds::StatusMask mask = fdds::StatusMask::sample_lost();
      t->reader = participant.subscriber()->create_datareader_with_profile(t->topic, profile, t->listener.get(), mask);
      if (!t->reader) throw bus::DdsError("cannot create a reader for " + ti.name + " with profile '" + profile + "'");
      t->reliable = t->reader->get_qos().reliability().kind == fdds::RELIABLE_RELIABILITY_QOS;
      if (ti.name == topics::heartbeat().name) {
        heartbeat_writer = participant.publisher()->create_datawriter_with_profile(t->topic, "heartbeat.writer");
        if (!heartbeat_writer) throw bus::DdsError("cannot create the heartbeat writer (profile heartbeat.writer)");
      }
      topic_states.push_back(std::move(t));
    }
    start_ns = realtime_ns();
    open_file();
  }

  ~Impl() {
    for (auto& t : topic_states) participant.subscriber()->delete_datareader(t->reader);
    if (heartbeat_writer) participant.publisher()->delete_datawriter(heartbeat_writer);
  }

  // ------------------------------------------------------------ file

  void open_file() {
    try {
      mcap::WriterOptions wo = opts.config.mcap;
      wo.profile = "";  // not ROS 2: the "ros2" profile would require ros2msg/ros2idl schemas
      wo.library = "talus-record " + mcap::contracts::software_version() + " (" + mcap::contracts::software_commit() +
                   "), Fast DDS " FASTRTPS_VERSION_STR;
      const auto dir = std::filesystem::path(opts.output_path).parent_path();
      if (!dir.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(dir, ec);
        if (ec) throw mcap::IoError("cannot create folder " + dir.string() + ": " + ec.message(), ec.value());
      }
      writer =
          std::make_unique<mcap::McapWriter>(std::make_unique<mcap::FileSink>(opts.output_path, opts.overwrite), wo);
      writer->write_metadata(trial_metadata());
      writer->write_metadata(version_metadata());
      writer->write_metadata(config_metadata());
      spdlog::info("recording to {} ({}{})", opts.output_path,
                   opts.config.mcap.compression == mcap::Compression::None
                       ? "uncompressed"
                       : mcap::compression_name(opts.config.mcap.compression),
                   opts.config.black_box ? ", black-box mode" : "");
      if (!participant.receive_buffer_shortfall().empty()) spdlog::warn("{}", participant.receive_buffer_shortfall());
    } catch (const mcap::IoError& e) {
      fail(e.what());
    }
  }

  void fail(const std::string& why) {
    if (failed) return;
    failed = true;
    failure = why;
    spdlog::error(
        "RECORDING FAILED: {}. Samples from now on are counted as unwritten; the recorder reports "
        "healthy=false on talus/heartbeat.",
        why);
    publish_heartbeat();  // tell the supervisor and dashboard at once
  }

  mcap::Metadata trial_metadata() const {
    const auto& t = opts.config.trial;
    mcap::Metadata m;
    m.name = "trial";
    m.metadata["trial"] = std::filesystem::path(opts.output_path).stem().string();
    m.metadata["subject_id"] = t.subject_id;
    m.metadata["subject_weight_kg"] = t.subject_weight_kg > 0 ? std::to_string(t.subject_weight_kg) : "";
    m.metadata["operator"] = t.operator_id;
    m.metadata["law"] = t.law;
    std::string gains;
    for (const auto& [k, v] : t.gains) {
      std::ostringstream s;
      s.precision(17);
      s << v;
      m.metadata["gain." + k] = s.str();
      gains += (gains.empty() ? "" : ", ") + k + "=" + s.str();
    }
    m.metadata["gains"] = gains;
    m.metadata["notes"] = t.notes;
    std::string devices;
    for (const auto& d : sys.devices) {
      devices += (devices.empty() ? "" : ", ") + d.name + ":" +
                 (d.kind == msg::DEVICE_KIND_CABLE ? "cable" : "series_elastic");
    }
    m.metadata["devices"] = devices;
    m.metadata["start_time_ns"] = std::to_string(start_ns);
    m.metadata["start_time_utc"] = iso8601_utc(start_ns);
    m.metadata["host"] = hostname();
    m.metadata["domain_id"] = std::to_string(sys.domain_id);
    m.metadata["mode"] = opts.config.black_box ? "black_box" : "continuous";
    // A capped receive buffer is part of how the data were taken (drops are counted anyway).
    if (!participant.receive_buffer_shortfall().empty())
      m.metadata["host_warning"] = participant.receive_buffer_shortfall();
    if (opts.config.black_box) {
      m.metadata["black_box_pre_s"] = std::to_string(opts.config.black_box_pre_s);
      m.metadata["black_box_post_s"] = std::to_string(opts.config.black_box_post_s);
    }
    m.metadata["log_time"] = "reception time at the recorder, CLOCK_REALTIME ns since the Unix epoch";
    m.metadata["publish_time"] = "DDS source timestamp of the writer, CLOCK_REALTIME ns since the Unix epoch";
    return m;
  }

  static mcap::Metadata version_metadata() {
    mcap::Metadata m;
    m.name = "version";  // same record name and keys as eProsima DDS Recorder
    m.metadata["release"] = mcap::contracts::software_version();
    m.metadata["commit"] = mcap::contracts::software_commit();
    m.metadata["fastdds"] = FASTRTPS_VERSION_STR;
    m.metadata["writer"] = "talus-record";
    return m;
  }

  mcap::Metadata config_metadata() const {
    mcap::Metadata m;
    m.name = "config";
    namespace fs = std::filesystem;
    std::error_code ec;
    std::size_t total = 0;
    auto add = [&](const fs::path& p, const std::string& key) {
      std::ifstream in(p, std::ios::binary);
      std::stringstream ss;
      ss << in.rdbuf();
      total += ss.str().size();
      if (total > (16u << 20)) return;
      m.metadata[key] = ss.str();
    };
    if (!opts.config_dir.empty() && fs::is_directory(opts.config_dir, ec)) {
      for (fs::recursive_directory_iterator it(opts.config_dir, ec), end; it != end; it.increment(ec)) {
        if (ec) break;
        if (!it->is_regular_file(ec)) continue;
        const auto ext = it->path().extension().string();
        if (ext != ".yaml" && ext != ".yml" && ext != ".xml") continue;
        add(it->path(), fs::relative(it->path(), opts.config_dir, ec).generic_string());
      }
    }
    // A --config outside the config folder is part of the trial too.
    if (!opts.config.file.empty()) {
      const auto rel = fs::relative(opts.config.file, opts.config_dir, ec).generic_string();
      if (ec || rel.rfind("..", 0) == 0 || !m.metadata.count(rel)) add(opts.config.file, opts.config.file);
    }
    m.metadata["_config_dir"] = opts.config_dir;
    return m;
  }

  // ------------------------------------------------------------ samples

  void ensure_channel(TopicState& t) {
    if (t.channel >= 0) return;
    const auto* schema = mcap::contracts::find(t.info.type_name);
    const uint16_t sid =
        writer->add_schema(t.info.type_name, mcap::contracts::kSchemaEncoding, schema ? schema->idl : "");
    mcap::KeyValues md;
    // The same "qos" key eProsima DDS Recorder writes, from the writer profile in force.
    fdds::DataWriterQos wq;
    const std::string wprofile = std::string(qos_class_name(t.info.qos)) + ".writer";
    if (participant.publisher()->get_datawriter_qos_from_profile(wprofile, wq) == ReturnCode_t::RETCODE_OK) {
      md["qos"] = std::string("reliability: ") + bool_text(wq.reliability().kind == fdds::RELIABLE_RELIABILITY_QOS) +
                  "\ndurability: " + bool_text(wq.durability().kind == fdds::TRANSIENT_LOCAL_DURABILITY_QOS) +
                  "\nownership: " + bool_text(wq.ownership().kind == fdds::EXCLUSIVE_OWNERSHIP_QOS) +
                  "\nkeyed: false\n";
    }
    md["talus_qos_class"] = qos_class_name(t.info.qos);
    md["topic_type"] = t.info.type_name;
    t.channel = writer->add_channel(sid, t.info.name, mcap::contracts::kMessageEncoding, md);
  }

  void write(std::size_t ti, uint32_t seq, uint64_t log, uint64_t pub, const std::vector<uint8_t>& bytes) {
    TopicState& t = *topic_states[ti];
    if (failed || !writer) {
      ++t.c.unwritten;
      return;
    }
    try {
      ensure_channel(t);
      writer->write(static_cast<uint16_t>(t.channel), seq, log, pub, bytes.data(), bytes.size());
      ++t.c.written;
    } catch (const mcap::IoError& e) {
      ++t.c.unwritten;
      fail(e.what());
    }
  }

  void check_sequence(TopicState& t, const std::array<uint8_t, 16>& writer, const std::string& key, uint64_t seq) {
    auto [it, fresh] = t.app_last.emplace(std::make_pair(writer, key), seq);
    if (fresh) return;
    if (seq > it->second + 1) t.c.sequence_gaps += seq - it->second - 1;
    else if (seq <= it->second) ++t.c.sequence_restarts;
    it->second = seq;
  }

  // Operator and safety events go into "operator_events" metadata records, batched so a busy
  // operator topic cannot split the recording into tiny chunks (metadata lives outside chunks);
  // a batch is written at least once per chunk_max_age, like the chunks themselves.
  // The events stay in their channels in full; the metadata summary is capped so a topic
  // flooded with requests cannot bloat the file's metadata.
  static constexpr uint64_t kMaxEventsInMetadata = 10000;

  void operator_event(const std::string& topic, int64_t log, mcap::KeyValues kv) {
    ++operator_events;
    if (events_written + pending_events.size() >= kMaxEventsInMetadata) return;
    kv["topic"] = topic;
    kv["log_time_ns"] = std::to_string(log);
    kv["time_utc"] = iso8601_utc(log);
    pending_events.push_back(std::move(kv));
  }

  void flush_events() {
    if (pending_events.empty() || failed || !writer) return;
    mcap::Metadata m;
    m.name = "operator_events";
    char prefix[16];
    for (const auto& kv : pending_events) {
      std::snprintf(prefix, sizeof prefix, "%06llu.", static_cast<unsigned long long>(events_written++));
      for (const auto& [k, v] : kv) m.metadata[prefix + k] = v;
    }
    pending_events.clear();
    try {
      writer->write_metadata(m);
    } catch (const mcap::IoError& e) {
      fail(e.what());
    }
  }

  // Contract-level checks: sequence numbers, black-box triggers, operator events.
  void inspect(TopicState& t, const std::array<uint8_t, 16>& writer, const std::vector<uint8_t>& b, int64_t log) {
    namespace c = wire;
    try {
      const std::string& type = t.info.type_name;
      if (type == "talus::msg::SensorSample") {
        c::deserialize(b.data(), b.size(), sensor);
        check_sequence(t, writer, "", sensor.sequence_number());
        t.loop.on_sample(sensor.sequence_number(), sensor.publish_time_ns(), sensor.counters());
      } else if (type == "talus::msg::ActuatorCommand") {
        c::deserialize(b.data(), b.size(), command);
        check_sequence(t, writer, "", command.sequence_number());
      } else if (type == "talus::msg::ControllerState") {
        c::deserialize(b.data(), b.size(), state);
        check_sequence(t, writer, "", state.sequence_number());
        const auto d = static_cast<std::size_t>(state.device_id());
        if (d < bridge_period_s.size() && bridge_period_s[d] > 0) t.tracking.set_period_s(bridge_period_s[d]);
        t.tracking.on_state(state, safety_state == msg::SAFETY_STATE_ARMED);
        t.tracked = true;
        t.device = d;
      } else if (type == "talus::msg::SafetyStatus") {
        c::deserialize(b.data(), b.size(), status);
        check_sequence(t, writer, "", status.sequence_number());
        const auto s = status.state();
        if (have_safety_state && is_latched(s) && !is_latched(safety_state)) {
          trigger(
              std::string(state_name(safety_state)) + " -> " + state_name(s) + ": " + status.state_reason().to_string(),
              log);
        }
        safety_state = s;
        have_safety_state = true;
      } else if (type == "talus::msg::SafetyEvent") {
        c::deserialize(b.data(), b.size(), event);
        check_sequence(t, writer, "", event.sequence_number());
        if (is_latched(event.to_state()) && !is_latched(event.from_state())) {
          trigger(std::string(state_name(event.from_state())) + " -> " + state_name(event.to_state()) + ": " +
                      event.reason().to_string(),
                  log);
        }
        mark_session(event, log);
        operator_event(t.info.name, log,
                       {{"kind", "safety_event"},
                        {"from_state", state_name(event.from_state())},
                        {"to_state", state_name(event.to_state())},
                        {"operator_id", event.operator_id().to_string()},
                        {"reason", event.reason().to_string()},
                        {"cause_detail", event.cause().detail().to_string()},
                        {"sequence_number", std::to_string(event.sequence_number())}});
      } else if (type == "talus::msg::Heartbeat") {
        c::deserialize(b.data(), b.size(), heartbeat);
        check_sequence(t, writer,
                       std::to_string(heartbeat.role()) + "/" + heartbeat.instance().to_string() + "/" +
                           heartbeat.host().to_string() + "/" + std::to_string(heartbeat.pid()),
                       heartbeat.counter());
        if (heartbeat.role() == msg::ROLE_BRIDGE && heartbeat.loop().period_ns() > 0) {
          for (const msg::DeviceId d : {msg::DEVICE_LEFT, msg::DEVICE_RIGHT}) {
            if (heartbeat.instance().to_string() == lower_name(d)) {
              bridge_period_s[static_cast<std::size_t>(d)] = static_cast<double>(heartbeat.loop().period_ns()) * 1e-9;
            }
          }
        }
      } else if (type == "talus::msg::OperatorRequest") {
        c::deserialize(b.data(), b.size(), request);
        operator_event(t.info.name, log,
                       {{"kind", "operator_request"},
                        {"request_id", std::to_string(request.request_id())},
                        {"command", std::to_string(request.command())},
                        {"law", std::to_string(request.law())},
                        {"device_id", std::to_string(request.device_id())},
                        {"operator_id", request.operator_id().to_string()},
                        {"origin", request.origin().to_string()},
                        {"reason", request.reason().to_string()}});
      } else if (type == "talus::msg::OperatorResponse") {
        c::deserialize(b.data(), b.size(), response);
        operator_event(t.info.name, log,
                       {{"kind", "operator_response"},
                        {"request_id", std::to_string(response.request_id())},
                        {"origin", response.origin().to_string()},
                        {"command", std::to_string(response.command())},
                        {"accepted", bool_text(response.accepted())},
                        {"resulting_state", state_name(response.resulting_state())},
                        {"reason", response.reason().to_string()}});
      }
    } catch (const std::exception& e) {
      if (t.c.decode_errors++ == 0)
        spdlog::warn("{}: cannot decode a sample ({}); it is still recorded", t.info.name, e.what());
    }
  }

  // A trial goes on after a trip or e-stop (reset, re-arm, same recording): each interruption
  // and each resumption is a metadata record of its own, so a reader finds them without
  // decoding the event channel.
  void mark_session(const msg::SafetyEvent& e, int64_t log) {
    const bool stop = is_latched(e.to_state()) && !is_latched(e.from_state());
    const bool resume = e.to_state() == msg::SAFETY_STATE_ARMED && interruptions > resumptions;
    if (!(stop || resume) || failed || !writer) return;
    mcap::Metadata m;
    m.name = stop ? "trial_interruption" : "trial_resumed";
    m.metadata = {{"index", std::to_string(stop ? ++interruptions : ++resumptions)},
                  {"time_ns", std::to_string(log)},
                  {"time_utc", iso8601_utc(log)},
                  {"from_state", state_name(e.from_state())},
                  {"to_state", state_name(e.to_state())},
                  {"operator_id", e.operator_id().to_string()},
                  {"reason", e.reason().to_string()}};
    if (stop) {
      m.metadata["cause_detail"] = e.cause().detail().to_string();
      m.metadata["cause_reason"] = std::to_string(e.cause().reason());
    }
    try {
      writer->write_metadata(m);
    } catch (const mcap::IoError& err) {
      fail(err.what());
    }
  }

  void trigger(const std::string& why, int64_t log) {
    if (!opts.config.black_box) return;
    spdlog::warn("black box: {} -> writing the last {:.1f} s and the next {:.1f} s", why, opts.config.black_box_pre_s,
                 opts.config.black_box_post_s);
    ++black_box_events;
    if (!failed && writer) {
      try {
        writer->write_metadata(mcap::Metadata{"black_box_event",
                                              {{"reason", why},
                                               {"time_ns", std::to_string(log)},
                                               {"time_utc", iso8601_utc(log)},
                                               {"pre_s", std::to_string(opts.config.black_box_pre_s)},
                                               {"post_s", std::to_string(opts.config.black_box_post_s)}}});
      } catch (const mcap::IoError& e) {
        fail(e.what());
      }
    }
    // The ring goes out first, in arrival order, then the window stays open for post_s.
    while (!ring.empty()) {
      Buffered& b = ring.front();
      write(b.topic, b.sequence, b.log_time, b.publish_time, b.bytes);
      ring_bytes -= b.bytes.size();
      ring.pop_front();
    }
    window_until_ns = std::max(window_until_ns, log + static_cast<int64_t>(opts.config.black_box_post_s * 1e9));
  }

  void buffer(std::size_t ti, uint32_t seq, int64_t log, int64_t pub, std::vector<uint8_t>&& bytes) {
    ring_bytes += bytes.size();
    ring.push_back(Buffered{ti, seq, static_cast<uint64_t>(log), static_cast<uint64_t>(pub), std::move(bytes)});
    const int64_t horizon = log - static_cast<int64_t>(opts.config.black_box_pre_s * 1e9);
    while (!ring.empty() &&
           (static_cast<int64_t>(ring.front().log_time) < horizon || ring_bytes > opts.config.black_box_max_bytes)) {
      if (static_cast<int64_t>(ring.front().log_time) >= horizon) ++ring_evicted_for_memory;
      ring_bytes -= ring.front().bytes.size();
      ring.pop_front();
    }
  }

  void on_sample(std::size_t ti, fdds::SampleInfo& info) {
    TopicState& t = *topic_states[ti];
    ++t.c.received;
    const uint64_t rtps = info.sample_identity.sequence_number().to64long();
    std::array<uint8_t, 16> guid{};
    const auto& g = info.sample_identity.writer_guid();
    std::copy(g.guidPrefix.value, g.guidPrefix.value + 12, guid.begin());
    std::copy(g.entityId.value, g.entityId.value + 4, guid.begin() + 12);
    auto [it, fresh] = t.rtps_last.emplace(guid, rtps);
    if (!fresh) {
      if (rtps > it->second + 1) t.c.rtps_gaps += rtps - it->second - 1;
      it->second = std::max(it->second, rtps);
    }
    const int64_t log = to_ns(info.reception_timestamp);
    const int64_t pub = to_ns(info.source_timestamp);
    if (!t.reliable) {
      deliver(ti, guid, rtps, log, pub, std::move(raw.bytes));
      raw.bytes = {};
      return;
    }
    auto r = t.reorder.try_emplace(guid, kReorderHoldNs, kReorderCapacity).first;
    released.clear();
    r->second.push(rtps, monotonic_ns(), Pending{log, pub, std::move(raw.bytes)}, released);
    raw.bytes = {};
    for (auto& item : released)
      deliver(ti, guid, item.sequence, item.payload.log_time, item.payload.publish_time, std::move(item.payload.bytes));
  }

  // Samples held for ordering whose wait is over (`all`: every one, at the end).
  void release_reordered(bool all) {
    const int64_t now = monotonic_ns();
    for (std::size_t ti = 0; ti < topic_states.size(); ++ti) {
      for (auto& [guid, r] : topic_states[ti]->reorder) {
        if (!r.held()) continue;
        released.clear();
        if (all) r.flush(released);
        else r.poll(now, released);
        for (auto& item : released) {
          deliver(ti, guid, item.sequence, item.payload.log_time, item.payload.publish_time,
                  std::move(item.payload.bytes));
        }
      }
    }
  }

  // One sample, in its writer's order: contract checks, then the black-box ring or the file.
  void deliver(std::size_t ti, const std::array<uint8_t, 16>& guid, uint64_t rtps, int64_t log, int64_t pub,
               std::vector<uint8_t>&& bytes) {
    TopicState& t = *topic_states[ti];
    inspect(t, guid, bytes, log);
    const auto seq = static_cast<uint32_t>(rtps);
    if (opts.config.black_box && log > window_until_ns) {
      if (failed) {
        ++t.c.unwritten;
        return;
      }
      buffer(ti, seq, log, pub, std::move(bytes));
      return;
    }
    write(ti, seq, static_cast<uint64_t>(log), static_cast<uint64_t>(pub), bytes);
  }

  // ------------------------------------------------------------ status

  uint64_t dropped_total() const {
    uint64_t n = 0;
    for (const auto& t : topic_states) n += dropped(*t);
    return n;
  }
  static uint64_t dropped(const TopicState& t) {
    // The contract's own sequence numbers when it has them, else RTPS gaps between received
    // samples. DDS's SAMPLE_LOST count is kept for information only: it also counts the samples
    // a writer had dropped before the recorder joined (GAPs sent to a late-joining reader).
    const bool app = !t.app_last.empty();
    return app ? t.c.sequence_gaps : t.c.rtps_gaps;
  }

  std::string status_text() const {
    if (failed) return "FAILED: " + failure;
    uint64_t n = 0;
    for (const auto& t : topic_states) n += t->c.received;
    return (opts.config.black_box ? "black box " : "recording ") +
           std::filesystem::path(opts.output_path).filename().string() + ": " + std::to_string(n) + " samples, " +
           std::to_string(dropped_total()) + " dropped";
  }

  void publish_heartbeat() {
    if (!heartbeat_writer) return;
    uint64_t n = 0;
    for (const auto& t : topic_states) n += t->c.received;
    msg::Heartbeat& hb = heartbeat_out.next(!failed, status_text(), n, nullptr, nullptr);
    hb.loop().overruns(dropped_total());
    RawSample s;
    s.bytes = wire::serialize(hb);
    heartbeat_writer->write(&s);
  }

  void report_drops(bool final) {
    for (auto& t : topic_states) t->c.dds_lost = t->listener->lost.load();
    const uint64_t d = dropped_total();
    if (d == reported_drops && !final) return;
    if (d != reported_drops) {
      std::string detail;
      for (const auto& t : topic_states) {
        if (dropped(*t)) detail += " " + t->info.name + "=" + std::to_string(dropped(*t));
      }
      spdlog::warn("{} samples dropped so far:{}", d, detail);
    }
    reported_drops = d;
  }

  mcap::Metadata end_metadata(int64_t end_ns) {
    mcap::Metadata m;
    m.name = "trial_end";
    m.metadata["end_time_ns"] = std::to_string(end_ns);
    m.metadata["end_time_utc"] = iso8601_utc(end_ns);
    m.metadata["duration_s"] = std::to_string((end_ns - start_ns) * 1e-9);
    uint64_t rec = 0, wr = 0;
    for (const auto& t : topic_states) {
      rec += t->c.received;
      wr += t->c.written;
      if (!t->c.received) continue;
      const std::string p = t->info.name + ".";
      m.metadata[p + "received"] = std::to_string(t->c.received);
      m.metadata[p + "written"] = std::to_string(t->c.written);
      m.metadata[p + "dropped"] = std::to_string(dropped(*t));
      m.metadata[p + "sequence_gaps"] = std::to_string(t->c.sequence_gaps);
      m.metadata[p + "rtps_gaps"] = std::to_string(t->c.rtps_gaps);
      m.metadata[p + "dds_lost"] = std::to_string(t->c.dds_lost);
      m.metadata[p + "sequence_restarts"] = std::to_string(t->c.sequence_restarts);
      m.metadata[p + "writers"] = std::to_string(t->rtps_last.size());
      if (t->loop.any()) {
        const LoopCounts& l = t->loop;
        m.metadata[p + "ticks"] = std::to_string(l.ticks());
        m.metadata[p + "ticks_per_s"] = std::to_string(l.ticks_per_s());
        m.metadata[p + "missed_deadlines"] = std::to_string(l.missed_deadlines());
        m.metadata[p + "missed_deadlines_fraction"] = std::to_string(l.fraction(l.missed_deadlines()));
        m.metadata[p + "missing_by_sequence"] = std::to_string(l.missing());
        m.metadata[p + "missing_by_sequence_fraction"] = std::to_string(l.fraction(l.missing()));
        m.metadata[p + "answers_late"] = std::to_string(l.answers_late());
        m.metadata[p + "answers_late_fraction"] = std::to_string(l.fraction(l.answers_late()));
      }
      if (t->tracked) {
        // The trial's tracking figures in the device's terms, while ARMED (keys name their units).
        const std::size_t d = t->device;
        const double period_s = d < bridge_period_s.size() && bridge_period_s[d] > 0 ? bridge_period_s[d] : 0.001;
        for (const auto& f : t->tracking.figures(period_s)) {
          std::ostringstream v;
          v.precision(f.count ? 20 : 6);
          v << f.value;
          m.metadata[p + f.key] = v.str();
        }
      }
      uint64_t late = 0;
      for (const auto& [g, r] : t->reorder) late += r.late();
      if (late) m.metadata[p + "out_of_order"] = std::to_string(late);
      if (t->c.unwritten) m.metadata[p + "unwritten"] = std::to_string(t->c.unwritten);
      if (t->c.decode_errors) m.metadata[p + "decode_errors"] = std::to_string(t->c.decode_errors);
    }
    m.metadata["samples_received"] = std::to_string(rec);
    m.metadata["samples_written"] = std::to_string(wr);
    m.metadata["samples_dropped"] = std::to_string(dropped_total());
    m.metadata["operator_events"] = std::to_string(operator_events);
    m.metadata["interruptions"] = std::to_string(interruptions);
    m.metadata["resumptions"] = std::to_string(resumptions);
    m.metadata["operator_events_in_metadata"] = std::to_string(events_written);
    if (opts.config.black_box) {
      m.metadata["black_box_events"] = std::to_string(black_box_events);
      m.metadata["black_box_evicted_for_memory"] = std::to_string(ring_evicted_for_memory);
    }
    const auto ws = writer->stats();
    m.metadata["writer_backpressure_waits"] = std::to_string(ws.backpressure_waits);
    m.metadata["writer_max_pending_bytes"] = std::to_string(ws.max_pending_bytes);
    m.metadata["complete"] = dropped_total() == 0 ? "true" : "false";
    return m;
  }

  int run() {
    const int64_t t0 = monotonic_ns();
    const int64_t hb_period = static_cast<int64_t>(1e9 / opts.config.heartbeat_hz);
    const int64_t report_period = static_cast<int64_t>(opts.config.drop_report_s * 1e9);
    int64_t next_hb = t0, next_report = t0 + report_period, next_events = t0;
    while (!shutdown_requested()) {
      const int64_t now = monotonic_ns();
      if (opts.duration_s > 0 && now - t0 >= static_cast<int64_t>(opts.duration_s * 1e9)) break;
      // Polling in batches instead of waking per sample: the reception timestamp (log_time) is
      // taken by DDS when the sample arrives, and the reader histories hold a second of samples,
      // so a short sleep costs no accuracy and saves a thread wake-up per sample.
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      for (std::size_t i = 0; i < topic_states.size(); ++i) {
        fdds::SampleInfo info;
        while (topic_states[i]->reader->take_next_sample(&raw, &info) == ReturnCode_t::RETCODE_OK) {
          if (info.valid_data) on_sample(i, info);
        }
      }
      release_reordered(false);
      if (!failed && writer) {
        try {
          writer->flush_if_older_than(std::chrono::nanoseconds(opts.config.chunk_max_age_ns));
        } catch (const mcap::IoError& e) {
          fail(e.what());
        }
        if (auto err = writer->error()) fail(*err);
      }
      const int64_t after = monotonic_ns();
      if (after >= next_events) {
        next_events = after + opts.config.chunk_max_age_ns;
        flush_events();
      }
      if (after >= next_hb) {
        next_hb = after + hb_period;
        publish_heartbeat();
      }
      if (after >= next_report) {
        next_report = after + report_period;
        report_drops(false);
      }
    }
    release_reordered(true);
    report_drops(true);
    const int64_t end_ns = realtime_ns();
    flush_events();
    if (!failed && writer) {
      try {
        writer->write_metadata(end_metadata(end_ns));
        writer->close();
      } catch (const mcap::IoError& e) {
        fail(e.what());
      }
    }
    publish_heartbeat();
    uint64_t rec = 0, wr = 0;
    for (const auto& t : topic_states) {
      rec += t->c.received;
      wr += t->c.written;
    }
    if (failed) {
      spdlog::error("recording {} FAILED: {} ({} samples received, {} written)", opts.output_path, failure, rec, wr);
      return 1;
    }
    const uint64_t d = dropped_total();
    if (d)
      spdlog::warn("recording {} is INCOMPLETE: {} samples dropped (see the trial_end metadata)", opts.output_path, d);
    spdlog::info("recorded {}: {} samples received, {} written, {} dropped, {} bytes", opts.output_path, rec, wr, d,
                 writer->stats().bytes_written);
    return 0;
  }

  SystemConfig sys;
  RecorderOptions opts;
  bus::Participant participant;
  std::set<std::string> registered;
  std::vector<std::unique_ptr<TopicState>> topic_states;
  fdds::DataWriter* heartbeat_writer = nullptr;
  std::unique_ptr<mcap::McapWriter> writer;
  int64_t start_ns = 0;
  bool failed = false;
  std::string failure;
  HeartbeatBuilder heartbeat_out{msg::ROLE_RECORDER, opts.instance};
  uint64_t reported_drops = 0;
  RawSample raw;
  std::vector<Reorder::Item> released;
  msg::SensorSample sensor;
  msg::ActuatorCommand command;
  msg::ControllerState state;
  std::array<double, 2> bridge_period_s{};  // by msg::DeviceId, from the bridges' heartbeats
  msg::SafetyStatus status;
  msg::SafetyEvent event;
  msg::Heartbeat heartbeat;
  msg::OperatorRequest request;
  msg::OperatorResponse response;
  msg::SafetyState safety_state = msg::SAFETY_STATE_BOOT;
  bool have_safety_state = false;
  std::deque<Buffered> ring;
  std::size_t ring_bytes = 0;
  uint64_t ring_evicted_for_memory = 0;
  int64_t window_until_ns = INT64_MIN;
  uint64_t black_box_events = 0;
  std::vector<mcap::KeyValues> pending_events;
  uint64_t operator_events = 0, events_written = 0;
  uint64_t interruptions = 0, resumptions = 0;
};

Recorder::Recorder(const SystemConfig& sys, RecorderOptions opts)
    : impl_(std::make_unique<Impl>(sys, std::move(opts))) {}
Recorder::~Recorder() = default;
int Recorder::run() { return impl_->run(); }

}  // namespace talus::record
