// talus-dashboard: the operator's live web page (docs/dashboard.md).
//
// Threads, and what each may block on:
//   dds     takes every Talus topic (raw CDR, as talus-record does) every 2 ms, decodes it into
//           the LiveModel (one mutex, short sections) and hands raw samples for Foxglove clients
//           to a bounded ring. Never touches a socket.
//   io      Boost.Beast: every HTTP/WebSocket client, the 5 ms tick that turns the model into
//           frames, operator requests to the supervisor (a DDS write never blocks: KEEP_LAST).
//   worker  the slow things that must not stall the io thread: Argon2id password checks and
//           loading recorded trials. Bounded job queue; "busy" when full.
// The E-STOP path is io thread -> DDS write only: no login, no worker, no file.
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include <spdlog/spdlog.h>
#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <nlohmann/json.hpp>

#include "server.hpp"
#include "talus/bus.hpp"
#include "talus/clock.hpp"
#include "talus/dashboard/auth.hpp"
#include "talus/dashboard/dashboard_config.hpp"
#include "talus/dashboard/live_model.hpp"
#include "talus/dashboard/request.hpp"
#include "talus/dashboard/trial.hpp"
#include "talus/heartbeat.hpp"
#include "talus/mcap/contracts.hpp"
#include "talus/process.hpp"
#include "talus/record/raw_type.hpp"
#include "talus/safety/names.hpp"
#include "talus/topics.hpp"
#include "talus/wire.hpp"

using namespace talus;
using namespace talus::dashboard;
using nlohmann::json;
namespace fdds = eprosima::fastdds::dds;
namespace fs = std::filesystem;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }
std::shared_ptr<const std::string> shared(std::string s) { return std::make_shared<const std::string>(std::move(s)); }
int64_t to_ns(const eprosima::fastrtps::rtps::Time_t& t) {
  return static_cast<int64_t>(t.seconds()) * 1'000'000'000 + static_cast<int64_t>(t.nanosec());
}

class MatchCounter : public fdds::DataWriterListener {
 public:
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override {
    matched = s.current_count;
  }
  std::atomic<int32_t> matched{0};
};

// ------------------------------------------------------------------ DDS side

struct RawMessage {
  uint32_t channel;  // index into DdsSide::topics (Foxglove channel id = index + 1)
  uint64_t log_time_ns;
  std::shared_ptr<const std::string> bytes;
};

class DdsSide {
 public:
  struct TopicState {
    topics::TopicInfo info;
    fdds::Topic* topic = nullptr;
    fdds::DataReader* reader = nullptr;
    std::atomic<bool> forward{false};  // some Foxglove client subscribed
  };

  DdsSide(const SystemConfig& sys, LiveModel& model, std::mutex& model_mutex)
      : participant_(sys, "talus-dashboard"), model_(model), model_mutex_(model_mutex) {
    std::set<std::string> registered;
    for (const auto& ti : topics::all({msg::DEVICE_LEFT, msg::DEVICE_RIGHT})) {
      if (!registered.count(ti.type_name)) {
        // Through the runtime, as every Talus type: no TypeInformation / TypeObject announced.
        participant_.register_type_support(
            fdds::TypeSupport(new record::RawType(ti.type_name, record::max_serialized_size(ti.type_name))));
        registered.insert(ti.type_name);
      }
      auto t = std::make_unique<TopicState>();
      t->info = ti;
      t->topic = participant_.topic(ti.name, ti.type_name);
      // A monitor sees every sample (the deep "record" readers) of the 1 kHz streams and the
      // event history; status, heartbeats and requests as a consumer does (newest, volatile).
      const bool deep = ti.qos == QosClass::Sensor || ti.qos == QosClass::Command || ti.qos == QosClass::State ||
                        ti.qos == QosClass::Event;
      const std::string profile = std::string(qos_class_name(ti.qos)) + (deep ? ".record" : ".reader");
      t->reader = participant_.subscriber()->create_datareader_with_profile(t->topic, profile, nullptr,
                                                                            fdds::StatusMask::none());
      if (!t->reader) throw bus::DdsError("cannot create a reader for " + ti.name + " with profile '" + profile + "'");
      if (ti.name == topics::operator_request().name) {
        request_writer_ =
            participant_.publisher()->create_datawriter_with_profile(t->topic, "operator.writer", &request_matches_);
        if (!request_writer_)
          throw bus::DdsError("cannot create the operator request writer (profile operator.writer)");
      }
      if (ti.name == topics::heartbeat().name) {
        heartbeat_writer_ = participant_.publisher()->create_datawriter_with_profile(t->topic, "heartbeat.writer");
        if (!heartbeat_writer_) throw bus::DdsError("cannot create the heartbeat writer (profile heartbeat.writer)");
      }
      topics_.push_back(std::move(t));
    }
  }

  ~DdsSide() {
    stop();
    for (auto& t : topics_) participant_.subscriber()->delete_datareader(t->reader);
    if (request_writer_) participant_.publisher()->delete_datawriter(request_writer_);
    if (heartbeat_writer_) participant_.publisher()->delete_datawriter(heartbeat_writer_);
  }

  void start() {
    thread_ = std::thread([this] { run(); });
  }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

  const std::vector<std::unique_ptr<TopicState>>& topics() const { return topics_; }
  int domain_id() const { return participant_.domain_id(); }

  bool write_request(const msg::OperatorRequest& r) {
    record::RawSample s;
    s.bytes = wire::serialize(r);
    return request_writer_->write(&s);
  }
  int32_t supervisors_matched() const { return request_matches_.matched; }

  void publish_heartbeat(const std::string& url, bool healthy, uint64_t cycles, const std::string& extra) {
    record::RawSample s;
    s.bytes = wire::serialize(heartbeat_.next(healthy, url + " " + extra, cycles, nullptr, nullptr));
    heartbeat_writer_->write(&s);
  }

  // Raw samples for Foxglove clients, oldest first; the ring holds `kRing` (then the oldest go).
  void take_raw(std::vector<RawMessage>& out) {
    std::lock_guard<std::mutex> lk(raw_mutex_);
    out.assign(raw_.begin(), raw_.end());
    raw_.clear();
  }
  uint64_t raw_dropped() const { return raw_dropped_; }
  uint64_t samples() const { return samples_; }
  uint64_t decode_errors() const { return decode_errors_; }

  // Operator responses seen since the last call.
  void take_responses(std::vector<msg::OperatorResponse>& out) {
    std::lock_guard<std::mutex> lk(resp_mutex_);
    out.swap(responses_);
    responses_.clear();
  }

 private:
  static constexpr std::size_t kRing = 8192;

  void run() {
    record::RawSample raw;
    msg::SensorSample ss;
    msg::ControllerState cs;
    msg::SafetyStatus st;
    msg::SafetyEvent ev;
    msg::OperatorRequest rq;
    msg::OperatorResponse rs;
    msg::Heartbeat hb;
    const std::string t_ss = wire::type_name<msg::SensorSample>();
    const std::string t_cs = wire::type_name<msg::ControllerState>();
    const std::string t_st = wire::type_name<msg::SafetyStatus>();
    const std::string t_ev = wire::type_name<msg::SafetyEvent>();
    const std::string t_rq = wire::type_name<msg::OperatorRequest>();
    const std::string t_rs = wire::type_name<msg::OperatorResponse>();
    const std::string t_hb = wire::type_name<msg::Heartbeat>();
    const std::string host = hostname();
    while (!stop_) {
      // Batches instead of a wake-up per sample (as talus-record): the deep readers hold a
      // second of samples, the reception time is DDS's.
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      for (std::size_t i = 0; i < topics_.size(); ++i) {
        auto& t = *topics_[i];
        fdds::SampleInfo info;
        while (t.reader->take_next_sample(&raw, &info) == ReturnCode_t::RETCODE_OK) {
          if (!info.valid_data) continue;
          ++samples_;
          const auto& type = t.info.type_name;
          try {
            std::lock_guard<std::mutex> lk(model_mutex_);
            const uint8_t* d = raw.bytes.data();
            const std::size_t n = raw.bytes.size();
            if (type == t_ss) {
              wire::deserialize(d, n, ss);
              model_.on_sample(ss);
            } else if (type == t_cs) {
              wire::deserialize(d, n, cs);
              model_.on_state(cs);
            } else if (type == t_st) {
              wire::deserialize(d, n, st);
              model_.on_status(st, "");
            } else if (type == t_ev) {
              wire::deserialize(d, n, ev);
              model_.on_event(ev);
            } else if (type == t_rq) {
              wire::deserialize(d, n, rq);
              model_.on_request(rq);
            } else if (type == t_rs) {
              wire::deserialize(d, n, rs);
              model_.on_response(rs);
              std::lock_guard<std::mutex> lr(resp_mutex_);
              if (responses_.size() < 256) responses_.push_back(rs);
            } else if (type == t_hb) {
              wire::deserialize(d, n, hb);
              // The clock offset is reception - stamp: DDS's reception time, not this batch's.
              const int64_t rx_real = to_ns(info.reception_timestamp);
              model_.on_heartbeat(hb, monotonic_ns(), rx_real > 0 ? rx_real : realtime_ns());
            }
          } catch (const std::exception& e) {
            if (decode_errors_++ < 10) spdlog::warn("{}: undecodable sample ({})", t.info.name, e.what());
            continue;
          }
          if (t.forward) {
            RawMessage m{static_cast<uint32_t>(i), static_cast<uint64_t>(to_ns(info.reception_timestamp)),
                         shared(std::string(raw.bytes.begin(), raw.bytes.end()))};
            std::lock_guard<std::mutex> lk(raw_mutex_);
            if (raw_.size() >= kRing) {
              raw_.pop_front();
              ++raw_dropped_;
            }
            raw_.push_back(std::move(m));
          }
        }
      }
    }
  }

  bus::Participant participant_;
  LiveModel& model_;
  std::mutex& model_mutex_;
  std::vector<std::unique_ptr<TopicState>> topics_;
  fdds::DataWriter* request_writer_ = nullptr;
  fdds::DataWriter* heartbeat_writer_ = nullptr;
  MatchCounter request_matches_;
  HeartbeatBuilder heartbeat_{msg::ROLE_DASHBOARD, "main"};
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::mutex raw_mutex_;
  std::deque<RawMessage> raw_;
  std::atomic<uint64_t> raw_dropped_{0}, samples_{0}, decode_errors_{0};
  std::mutex resp_mutex_;
  std::vector<msg::OperatorResponse> responses_;
};

// ------------------------------------------------------------------ worker

class Worker {
 public:
  explicit Worker(std::size_t capacity) : capacity_(capacity), thread_([this] { run(); }) {}
  ~Worker() {
    {
      std::lock_guard<std::mutex> lk(m_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  bool post(std::function<void()> job) {
    {
      std::lock_guard<std::mutex> lk(m_);
      if (jobs_.size() >= capacity_) return false;
      jobs_.push_back(std::move(job));
    }
    cv_.notify_one();
    return true;
  }

 private:
  void run() {
    for (;;) {
      std::function<void()> job;
      {
        std::unique_lock<std::mutex> lk(m_);
        cv_.wait(lk, [&] { return stop_ || !jobs_.empty(); });
        if (stop_) return;
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      try {
        job();
      } catch (const std::exception& e) {
        spdlog::error("worker job failed: {}", e.what());
      }
    }
  }
  std::size_t capacity_;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> jobs_;
  bool stop_ = false;
  std::thread thread_;
};

// ------------------------------------------------------------------ the page and Foxglove

class Dashboard : public Handler {
 public:
  Dashboard(boost::asio::io_context& io, const DashboardConfig& cfg, std::string users_file, DdsSide& dds,
            LiveModel& model, std::mutex& model_mutex)
      : io_(io),
        cfg_(cfg),
        users_file_(std::move(users_file)),
        dds_(dds),
        model_(model),
        model_mutex_(model_mutex),
        worker_(8),
        limiter_(login_limiter_params(cfg)),
        sessions_(64, static_cast<int64_t>(cfg.session_idle_s * 1e9), static_cast<int64_t>(cfg.session_max_s * 1e9)),
        timer_(io),
        origin_(("talus-dashboard@" + hostname()).substr(0, 64)),
        next_request_id_(static_cast<uint64_t>(realtime_ns())) {
    // Unknown operators are checked against this too, so a wrong name costs as long as a
    // wrong password.
    dummy_hash_ = auth::hash_password(auth::new_token());
  }

  static auth::LoginLimiter::Params login_limiter_params(const DashboardConfig& c) {
    auth::LoginLimiter::Params p;
    p.free_attempts = c.login_free_attempts;
    p.base_delay_ns = static_cast<int64_t>(c.login_delay_s * 1e9);
    p.max_delay_ns = static_cast<int64_t>(c.login_delay_max_s * 1e9);
    return p;
  }

  void set_url(const std::string& url) { url_ = url; }
  void set_server(Server* s) { server_ = s; }
  void start() { tick(); }

  // ---------------------------------------------------------------- HTTP API
  void http(const HttpRequest& req, std::function<void(HttpResponse)> reply) override {
    HttpResponse res;
    auto err = [&](int status, const std::string& why) {
      res.status = status;
      res.body = dump(json{{"error", why}});
      reply(res);
    };
    if (req.path == "/api/info") {
      json topics = json::array();
      for (const auto& t : dds_.topics()) topics.push_back(t->info.name);
      const char* trial_dir = getenv("TALUS_TRIAL_DIR");
      res.body = dump(json{{"name", "talus-dashboard"},
                           {"version", mcap::contracts::software_version()},
                           {"commit", mcap::contracts::software_commit()},
                           {"host", hostname()},
                           {"origin", origin_},
                           {"url", url_},
                           {"domain", dds_.domain_id()},
                           {"trials_dir", fs::absolute(cfg_.trials_dir).string()},
                           {"trial_dir", trial_dir ? trial_dir : ""},
                           {"topics", topics},
                           {"column_s", cfg_.plot_window_s / cfg_.plot_columns},
                           {"window_s", cfg_.plot_window_s},
                           {"stale_ms", cfg_.health_stale_ms},
                           {"tls", cfg_.tls}});
      return reply(res);
    }
    if (req.path == "/api/trials") {
      json list = json::array();
      for (const auto& f : list_trials(cfg_.trials_dir)) {
        list.push_back(json{{"path", f.path}, {"bytes", f.bytes}, {"mtime_s", f.mtime_s}});
      }
      res.body = dump(json{{"root", fs::absolute(cfg_.trials_dir).string()}, {"trials", list}});
      return reply(res);
    }
    if (req.path == "/api/trial/open" || req.path == "/api/trial/view" || req.path == "/api/trial/csv") {
      auto it = req.query.find("path");
      if (it == req.query.end()) return err(400, "missing ?path=");
      const std::string rel = it->second;
      const std::string full = resolve_trial(cfg_.trials_dir, rel);
      if (full.empty()) return err(404, "no recording '" + rel.substr(0, 200) + "' in " + cfg_.trials_dir);
      auto num = [&](const char* k, double fallback) {
        auto q = req.query.find(k);
        if (q == req.query.end()) return fallback;
        try {
          return std::stod(q->second);
        } catch (...) {
          return fallback;
        }
      };
      const double t0 = num("t0", -1e18), t1 = num("t1", 1e18);
      const auto columns = static_cast<std::size_t>(std::clamp(num("columns", 1000), 10.0, 4000.0));
      const std::string what = req.path.substr(11);
      const int max_samples = cfg_.review_max_samples, max_rows = cfg_.csv_max_rows;
      auto self_reply = [this, reply](const HttpResponse& r) { boost::asio::post(io_, [reply, r] { reply(r); }); };
      std::shared_ptr<Trial> cached;
      if (trial_ && trial_path_ == full) cached = trial_;
      const bool queued =
          worker_.post([this, full, rel, what, t0, t1, columns, max_samples, max_rows, cached, self_reply] {
            HttpResponse r;
            try {
              std::shared_ptr<Trial> tr = cached;
              if (!tr) {
                const int64_t start = monotonic_ns();
                tr = std::shared_ptr<Trial>(Trial::load(full, rel, static_cast<std::size_t>(max_samples)));
                spdlog::info("review: loaded {} in {:.0f} ms", full, (monotonic_ns() - start) * 1e-6);
                boost::asio::post(io_, [this, tr, full] {
                  trial_ = tr;
                  trial_path_ = full;
                });
              }
              const auto to_ns = [](double s) { return static_cast<int64_t>(std::clamp(s, -9e9, 9e9) * 1e9); };
              if (what == "open") {
                r.body = tr->info_json();
              } else if (what == "view") {
                r.body = tr->view_json(to_ns(t0), to_ns(t1), columns);
              } else {
                r.content_type = "text/csv; charset=utf-8";
                std::string stem = fs::path(rel).stem().string();
                r.disposition = "attachment; filename=\"" + stem + ".csv\"";
                r.body = tr->csv(to_ns(t0), to_ns(t1), static_cast<std::size_t>(max_rows));
              }
            } catch (const std::exception& e) {
              r.status = 422;
              r.body = dump(json{{"error", e.what()}});
            }
            self_reply(r);
          });
      if (!queued) return err(503, "busy: try again");
      return;
    }
    err(404, "no such API: " + req.path.substr(0, 100));
  }

  // ---------------------------------------------------------------- WebSocket
  void on_open(const ClientPtr& c) override {
    clients_[c->id()] = c;
    spdlog::info("client {} connected from {}{}", c->id(), c->remote(), c->foxglove() ? " (Foxglove)" : "");
    if (c->foxglove()) {
      c->send({FrameKind::Control, "",
               shared(dump(json{{"op", "serverInfo"},
                                {"name", "talus-dashboard"},
                                {"capabilities", json::array()},
                                {"supportedEncodings", json::array()},
                                {"metadata", {{"host", hostname()}}},
                                {"sessionId", std::to_string(realtime_ns())}}))});
      json channels = json::array();
      for (std::size_t i = 0; i < dds_.topics().size(); ++i) {
        const auto& ti = dds_.topics()[i]->info;
        const auto* schema = mcap::contracts::find(ti.type_name);
        channels.push_back(json{{"id", i + 1},
                                {"topic", ti.name},
                                {"encoding", mcap::contracts::kMessageEncoding},
                                {"schemaName", ti.type_name},
                                {"schema", schema ? schema->idl : ""},
                                {"schemaEncoding", mcap::contracts::kSchemaEncoding}});
      }
      c->send({FrameKind::Control, "", shared(dump(json{{"op", "advertise"}, {"channels", channels}}))});
      return;
    }
    // One rendering shared by every page that connects within 200 ms (a hundred at once).
    const int64_t now = monotonic_ns();
    if (!snapshot_ || now - snapshot_ns_ > 200'000'000) {
      LiveModel::Snapshot snap;
      {
        std::lock_guard<std::mutex> lk(model_mutex_);
        snap = model_.snapshot();
      }
      snapshot_ = shared(LiveModel::render(snap));
      snapshot_ns_ = now;
    }
    std::string status;
    {
      std::lock_guard<std::mutex> lk(model_mutex_);
      status = model_.status_frame();
    }
    c->send({FrameKind::Control, "",
             shared(dump(json{{"t", "hello"},
                              {"origin", origin_},
                              {"host", hostname()},
                              {"client", c->id()},
                              {"window_s", cfg_.plot_window_s},
                              {"stale_ms", cfg_.health_stale_ms}}))});
    c->send({FrameKind::Control, "", snapshot_});
    if (!status.empty()) c->send({FrameKind::Keyed, "status", shared(status)});
  }

  void on_close(const ClientPtr& c) override {
    clients_.erase(c->id());
    if (c->foxglove()) update_forwarding();
  }

  void on_message(const ClientPtr& c, const std::string& data, bool binary) override {
    if (c->foxglove()) return on_foxglove(c, data, binary);
    if (binary) return answer(c, 0, false, "binary messages are not understood here");
    const ParseResult p = parse_request(data, static_cast<std::size_t>(cfg_.max_message_bytes));
    if (!p.request) {
      spdlog::warn("client {} ({}): refused message: {}", c->id(), c->remote(), p.error);
      return answer(c, p.id, false, p.error);
    }
    const ClientRequest& r = *p.request;
    switch (r.op) {
      case Op::Ping:
        return answer(c, r.id, true, "pong");
      case Op::Estop:
        return estop(c, r);
      case Op::Login:
        return login(c, r);
      case Op::Logout: {
        sessions_.remove(r.token);
        return answer(c, r.id, true, "logged out");
      }
      default:
        return operator_command(c, r);
    }
  }

 private:
  struct Pending {
    std::weak_ptr<Client> client;
    uint64_t page_id = 0;
    msg::OperatorRequest req;
    int64_t first_ns = 0, last_send_ns = 0;
  };

  void answer(const ClientPtr& c, uint64_t id, bool ok, const std::string& text, json extra = json::object()) {
    extra["t"] = "ack";
    extra["id"] = id;
    extra["ok"] = ok;
    extra["text"] = text;
    c->send({FrameKind::Control, "", shared(dump(extra))});
  }

  void send_request(const ClientPtr& c, uint64_t page_id, msg::OperatorCommand cmd, const std::string& operator_id,
                    const std::string& reason, msg::ControlLaw law = msg::LAW_NONE,
                    msg::DeviceId dev = msg::DEVICE_LEFT) {
    Pending p;
    p.client = c;
    p.page_id = page_id;
    p.req.request_id(++next_request_id_);
    p.req.command(cmd);
    p.req.law(law);
    p.req.device_id(dev);
    p.req.operator_id(operator_id.substr(0, 64));
    p.req.origin(origin_);
    p.req.reason(reason.substr(0, 128));
    p.first_ns = p.last_send_ns = monotonic_ns();
    p.req.publish_time_ns(realtime_ns());
    const bool written = dds_.write_request(p.req);
    spdlog::info("{} by {} from client {} ({}): request {} sent{}", safety::command_name(cmd), operator_id, c->id(),
                 c->remote(), p.req.request_id(),
                 dds_.supervisors_matched() ? "" : " (no supervisor matched yet: resending until the timeout)");
    if (!written) spdlog::warn("DDS write of the {} request failed (resending)", safety::command_name(cmd));
    while (pending_.size() >= 64) pending_.pop_front();
    pending_.push_back(p);
    answer(c, page_id, true, "sent",
           json{{"stage", "sent"}, {"request_id", p.req.request_id()}, {"supervisors", dds_.supervisors_matched()}});
  }

  void estop(const ClientPtr& c, const ClientRequest& r) {
    // Always allowed. The operator's name when a session is known, anything else is fine too.
    std::string who;
    try {
      if (!r.token.empty()) {
        if (auto u = sessions_.user_of(r.token, monotonic_ns())) who = *u;
      }
    } catch (...) {
    }
    if (who.empty()) who = "anonymous@" + c->remote().substr(0, c->remote().rfind(':'));
    send_request(c, r.id, msg::OPERATOR_ESTOP, who, r.reason.empty() ? "dashboard E-STOP" : r.reason);
  }

  void operator_command(const ClientPtr& c, const ClientRequest& r) {
    const auto user = sessions_.user_of(r.token, monotonic_ns());
    if (!user) {
      spdlog::warn("{} from client {} ({}) refused: not logged in", op_name(r.op), c->id(), c->remote());
      return answer(c, r.id, false, std::string(op_name(r.op)) + " needs an operator login", json{{"login", true}});
    }
    msg::OperatorCommand cmd = msg::OPERATOR_ARM;
    msg::ControlLaw law = msg::LAW_NONE;
    msg::DeviceId dev = msg::DEVICE_LEFT;
    switch (r.op) {
      case Op::Arm:
        cmd = msg::OPERATOR_ARM;
        break;
      case Op::Disarm:
        cmd = msg::OPERATOR_DISARM;
        break;
      case Op::Reset:
        cmd = msg::OPERATOR_RESET;
        break;
      case Op::SelectLaw:
        cmd = msg::OPERATOR_SELECT_LAW;
        law = r.law == "adaptive_backstepping" ? msg::LAW_ADAPTIVE_BACKSTEPPING
              : r.law == "pid"                 ? msg::LAW_PID
              : r.law == "switched_cable"      ? msg::LAW_SWITCHED_CABLE
                                               : msg::LAW_NONE;
        dev = r.device == "right" ? msg::DEVICE_RIGHT : msg::DEVICE_LEFT;
        break;
      default:
        return answer(c, r.id, false, "not an operator command");
    }
    send_request(c, r.id, cmd, *user, r.reason.empty() ? std::string("from the dashboard") : r.reason, law, dev);
  }

  void login(const ClientPtr& c, const ClientRequest& r) {
    const int64_t now = monotonic_ns();
    const std::string addr = c->remote().substr(0, c->remote().rfind(':'));
    const int64_t wait = std::max(limiter_.wait_ns("user:" + r.user, now), limiter_.wait_ns("addr:" + addr, now));
    if (wait > 0) {
      spdlog::warn("login as '{}' from {} refused: rate limited ({:.1f} s to wait)", r.user, c->remote(), wait * 1e-9);
      return answer(c, r.id, false,
                    "too many failed logins: wait " + std::to_string((wait + 999'999'999) / 1'000'000'000) + " s",
                    json{{"retry_s", wait * 1e-9}});
    }
    std::weak_ptr<Client> weak = c;
    const std::string user = r.user, password = r.password, file = users_file_;
    const uint64_t id = r.id;
    const bool queued = worker_.post([this, weak, user, password, file, id, addr] {
      bool ok = false;
      std::string why;
      try {
        const auto store = auth::UserStore::load(file);
        const auth::User* u = store.find(user);
        ok = auth::verify_password(u ? u->hash : dummy_hash_, password) && u;
      } catch (const std::exception& e) {
        why = e.what();
      }
      boost::asio::post(io_, [this, weak, user, id, addr, ok, why] {
        auto c = weak.lock();
        const int64_t now2 = monotonic_ns();
        if (!ok) {
          limiter_.failure("user:" + user, now2);
          limiter_.failure("addr:" + addr, now2);
          spdlog::warn("login as '{}' from {} FAILED{}", user, addr, why.empty() ? "" : ": " + why);
          if (c) answer(c, id, false, why.empty() ? "wrong operator name or password" : "login unavailable: " + why);
          return;
        }
        limiter_.success("user:" + user);
        limiter_.success("addr:" + addr);
        const std::string token = auth::new_token();
        sessions_.create(token, user, now2);
        spdlog::info("operator '{}' logged in from {}", user, addr);
        if (c) answer(c, id, true, "logged in as " + user, json{{"token", token}, {"user", user}});
      });
    });
    if (!queued) answer(c, r.id, false, "login busy: try again in a moment");
  }

  // ---------------------------------------------------------------- Foxglove (read-only)
  void on_foxglove(const ClientPtr& c, const std::string& data, bool binary) {
    auto status = [&](int level, const std::string& text) {
      c->send({FrameKind::Control, "", shared(dump(json{{"op", "status"}, {"level", level}, {"message", text}}))});
    };
    if (binary) return status(2, "this server is read-only: client publishing is not supported");
    const json j = json::parse(data, nullptr, false);
    if (!j.is_object() || !j.contains("op") || !j["op"].is_string())
      return status(2, "expected a JSON object with 'op'");
    const std::string op = j["op"].get<std::string>();
    if (op == "subscribe" && j.contains("subscriptions") && j["subscriptions"].is_array()) {
      for (const auto& s : j["subscriptions"]) {
        if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !s["id"].is_number_unsigned() ||
            !s["channelId"].is_number_unsigned()) {
          status(2, "bad subscription");
          continue;
        }
        const auto ch = s["channelId"].get<uint64_t>();
        if (ch < 1 || ch > dds_.topics().size()) {
          status(2, "no channel " + std::to_string(ch));
          continue;
        }
        if (c->subscriptions.size() >= 64) {
          status(2, "too many subscriptions");
          break;
        }
        c->subscriptions[static_cast<uint32_t>(s["id"].get<uint64_t>())] = static_cast<uint32_t>(ch);
      }
      update_forwarding();
      return;
    }
    if (op == "unsubscribe" && j.contains("subscriptionIds") && j["subscriptionIds"].is_array()) {
      for (const auto& s : j["subscriptionIds"]) {
        if (s.is_number_unsigned()) c->subscriptions.erase(static_cast<uint32_t>(s.get<uint64_t>()));
      }
      update_forwarding();
      return;
    }
    status(2, "unsupported op '" + op.substr(0, 32) + "' (read-only server: subscribe, unsubscribe)");
  }

  void update_forwarding() {
    std::vector<bool> fw(dds_.topics().size(), false);
    for (auto& [id, w] : clients_) {
      auto c = w.lock();
      if (!c || !c->foxglove()) continue;
      for (auto& [sub, ch] : c->subscriptions) fw[ch - 1] = true;
    }
    for (std::size_t i = 0; i < fw.size(); ++i) dds_.topics()[i]->forward = fw[i];
  }

  // ---------------------------------------------------------------- the tick
  void broadcast(const Frame& f, bool foxglove = false) {
    for (auto it = clients_.begin(); it != clients_.end();) {
      auto c = it->second.lock();
      if (!c) {
        it = clients_.erase(it);
        continue;
      }
      ++it;
      if (c->foxglove() == foxglove) c->send(f);
    }
  }

  void tick() {
    const int64_t now = monotonic_ns();
    ++ticks_;
    // Foxglove: raw samples to the subscribers.
    dds_.take_raw(raw_);
    if (!raw_.empty()) {
      for (auto& [id, w] : clients_) {
        auto c = w.lock();
        if (!c || !c->foxglove() || c->subscriptions.empty()) continue;
        for (const auto& m : raw_) {
          for (const auto& [sub, ch] : c->subscriptions) {
            if (ch != m.channel + 1) continue;
            if (c->congested()) {  // it does not read: do not even build the frame
              c->skipped(1);
              continue;
            }
            std::string b(13 + m.bytes->size(), '\0');
            b[0] = 0x01;
            for (int k = 0; k < 4; ++k) b[1 + k] = static_cast<char>((sub >> (8 * k)) & 0xff);
            for (int k = 0; k < 8; ++k) b[5 + k] = static_cast<char>((m.log_time_ns >> (8 * k)) & 0xff);
            std::copy(m.bytes->begin(), m.bytes->end(), b.begin() + 13);
            c->send({FrameKind::Droppable, "", shared(std::move(b)), true});
          }
        }
      }
      raw_.clear();
    }
    // Answers to our operator requests.
    dds_.take_responses(responses_);
    for (const auto& r : responses_) {
      if (r.origin() != origin_) continue;
      for (auto it = pending_.begin(); it != pending_.end(); ++it) {
        if (it->req.request_id() != r.request_id()) continue;
        if (auto c = it->client.lock()) {
          answer(c, it->page_id, r.accepted(),
                 std::string(r.accepted() ? "accepted" : "refused") + ": " + r.reason().c_str(),
                 json{{"stage", "answered"},
                      {"command", safety::command_name(r.command())},
                      {"state", safety::state_name(r.resulting_state())},
                      {"latency_ms", (now - it->first_ns) * 1e-6}});
        }
        spdlog::info("{} request {} {} by the supervisor ({:.1f} ms): {}", safety::command_name(r.command()),
                     r.request_id(), r.accepted() ? "accepted" : "REFUSED", (now - it->first_ns) * 1e-6,
                     r.reason().c_str());
        pending_.erase(it);
        break;
      }
    }
    responses_.clear();
    // Resend unanswered requests (same id: the supervisor applies a request once); give up at the timeout.
    for (auto it = pending_.begin(); it != pending_.end();) {
      if (now - it->first_ns > static_cast<int64_t>(cfg_.request_timeout_ms * 1e6)) {
        if (auto c = it->client.lock()) {
          answer(c, it->page_id, false,
                 std::string("no answer from the supervisor within ") +
                     std::to_string(static_cast<int>(cfg_.request_timeout_ms)) + " ms" +
                     (dds_.supervisors_matched() ? "" : " (no supervisor on the DDS domain)"),
                 json{{"stage", "timeout"}, {"command", safety::command_name(it->req.command())}});
        }
        spdlog::error("{} request {} got no answer from the supervisor", safety::command_name(it->req.command()),
                      it->req.request_id());
        it = pending_.erase(it);
        continue;
      }
      if (now - it->last_send_ns > static_cast<int64_t>(cfg_.request_resend_ms * 1e6)) {
        it->last_send_ns = now;
        dds_.write_request(it->req);
      }
      ++it;
    }
    // The page: plot frames at frame_hz, status on change and at 10 Hz, events as they come,
    // health at 10 Hz.
    const bool frame_due = now - last_frame_ns_ >= static_cast<int64_t>(1e9 / cfg_.frame_hz);
    const bool slow_due = now - last_slow_ns_ >= 100'000'000;
    std::string plot, status, health;
    std::vector<std::string> events;
    bool status_changed = false;
    {
      std::lock_guard<std::mutex> lk(model_mutex_);
      if (frame_due) plot = model_.plot_frame(realtime_ns());
      status_changed = model_.status_changed_since_last_frame();
      if (status_changed || slow_due) status = model_.status_frame();
      if (slow_due) health = model_.health_frame(now);
      events = model_.take_event_frames();
    }
    if (frame_due) {
      // On a fixed grid (not "now"): the 5 ms tick would otherwise stretch every period.
      const int64_t period = static_cast<int64_t>(1e9 / cfg_.frame_hz);
      last_frame_ns_ = std::max(last_frame_ns_ + period, now - period);
      if (!plot.empty()) broadcast({FrameKind::Droppable, "", shared(std::move(plot))});
    }
    for (auto& e : events) broadcast({FrameKind::Control, "", shared(std::move(e))});
    if (!status.empty()) broadcast({FrameKind::Keyed, "status", shared(std::move(status))});
    if (slow_due) {
      last_slow_ns_ = now;
      broadcast({FrameKind::Keyed, "health", shared(std::move(health))});
      // 10 Hz like every process; the URL is in the status text (talus-launch prints it).
      dds_.publish_heartbeat(url_, true, dds_.samples(), std::to_string(clients_.size()) + " clients");
      for (auto& [id, w] : clients_) {
        auto c = w.lock();
        if (!c || c->foxglove() || c->dropped() == c->last_drop_reported) continue;
        c->last_drop_reported = c->dropped();
        c->send({FrameKind::Keyed, "drops", shared(dump(json{{"t", "drops"}, {"frames", c->dropped()}}))});
      }
    }
    if (now - last_second_ns_ >= 1'000'000'000) {
      last_second_ns_ = now;
      if (server_) server_->check_stalls();
    }
    timer_.expires_after(std::chrono::milliseconds(5));
    timer_.async_wait([this](const boost::system::error_code& ec) {
      if (!ec && !shutdown_requested()) tick();
      if (shutdown_requested()) io_.stop();
    });
  }

  boost::asio::io_context& io_;
  DashboardConfig cfg_;
  std::string users_file_;
  DdsSide& dds_;
  LiveModel& model_;
  std::mutex& model_mutex_;
  Worker worker_;
  auth::LoginLimiter limiter_;
  auth::SessionTable sessions_;
  boost::asio::steady_timer timer_;
  std::string origin_, url_, dummy_hash_;
  uint64_t next_request_id_;
  Server* server_ = nullptr;
  std::map<uint64_t, std::weak_ptr<Client>> clients_;
  std::deque<Pending> pending_;
  std::vector<RawMessage> raw_;
  std::vector<msg::OperatorResponse> responses_;
  std::shared_ptr<Trial> trial_;
  std::string trial_path_;
  std::shared_ptr<const std::string> snapshot_;
  int64_t snapshot_ns_ = 0;
  int64_t last_frame_ns_ = 0, last_slow_ns_ = 0, last_second_ns_ = 0;
  uint64_t ticks_ = 0;
};

std::string resolve_in(const std::string& dir, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(dir) / p).string();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "talus-dashboard: the operator's live web page (safety state, plots, health, e-stop) and a read-only "
      "Foxglove WebSocket server"};
  CommonOptions common;
  add_common_options(app, common);
  std::string config_file, address, url_file, trials_dir, web_root;
  int port = -1;
  app.add_option("--config", config_file, "dashboard configuration (default: <config-dir>/dashboard.yaml)");
  app.add_option("--address", address, "listen address (overrides dashboard.listen.address)");
  app.add_option("--port", port, "listen port, 0 = any free one (overrides dashboard.listen.port)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--trials-dir", trials_dir,
                 "folder of recorded trials for review mode (overrides dashboard.trials_dir)");
  app.add_option("--web-root", web_root, "folder of the built page (overrides dashboard.web_root)");
  app.add_option("--url-file", url_file, "write the page's URL to this file once listening");
  return run_cli("talus-dashboard", app, argc, argv, [&]() -> int {
    const SystemConfig sys = load_system(common, "talus-dashboard");
    const std::string cfg_path = config_path(common, config_file, "dashboard.yaml");
    DashboardConfig cfg = load_dashboard_config(cfg_path);
    const std::string cfg_dir = fs::path(cfg_path).parent_path().string();
    if (!address.empty()) cfg.address = address;
    if (port >= 0) cfg.port = port;
    if (!trials_dir.empty()) cfg.trials_dir = trials_dir;
    if (!web_root.empty()) cfg.web_root = web_root;
    const std::string users_file = resolve_in(cfg_dir, cfg.users_file);
    {
      const auto store = auth::UserStore::load(users_file);  // errors now, with file:line:key
      if (store.users().empty()) {
        spdlog::warn(
            "no operators in {}: ARM/DISARM/RESET need a login (./talus dashboard-user add NAME); E-STOP works without",
            users_file);
      }
    }

    ModelParams mp;
    mp.column_ns = static_cast<int64_t>(cfg.plot_window_s * 1e9 / cfg.plot_columns);
    mp.window_columns = static_cast<std::size_t>(cfg.plot_columns);
    mp.stale_ns = static_cast<int64_t>(cfg.health_stale_ms * 1e6);
    mp.max_clock_offset_ns = static_cast<int64_t>(cfg.health_max_clock_offset_ms * 1e6);
    LiveModel model(mp);
    std::mutex model_mutex;

    install_shutdown_handlers();
    DdsSide dds(sys, model, model_mutex);
    boost::asio::io_context io(1);
    Dashboard dash(io, cfg, users_file, dds, model, model_mutex);
    ServerOptions so;
    so.address = cfg.address;
    so.port = static_cast<uint16_t>(cfg.port);
    so.tls = cfg.tls;
    so.certificate_file = resolve_in(cfg_dir, cfg.tls_certificate);
    so.private_key_file = resolve_in(cfg_dir, cfg.tls_private_key);
    so.max_clients = static_cast<std::size_t>(cfg.max_clients);
    so.queue_frames = static_cast<std::size_t>(cfg.client_queue_frames);
    so.queue_bytes = static_cast<std::size_t>(cfg.client_queue_bytes);
    so.max_message_bytes = static_cast<std::size_t>(cfg.max_message_bytes);
    so.web_root = cfg.web_root.empty() ? std::string(TALUS_DASHBOARD_WWW) : cfg.web_root;
    Server server(io, so, dash);
    dash.set_server(&server);
    dash.set_url(server.url());
    if (!url_file.empty()) {
      std::ofstream(url_file + ".tmp") << server.url() << "\n";
      fs::rename(url_file + ".tmp", url_file);
    }
    std::cout << "talus-dashboard: open " << server.url() << "  (DDS domain " << sys.domain_id << ")" << std::endl;
    spdlog::info("serving {} on {} (web root {}), DDS domain {}", cfg.tls ? "HTTPS" : "HTTP", server.url(), so.web_root,
                 sys.domain_id);
    dds.start();
    dash.start();
    io.run();
    spdlog::info("stopping");
    server.stop();
    dds.stop();
    return 0;
  });
}
