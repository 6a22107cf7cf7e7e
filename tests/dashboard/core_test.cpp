// talus_dashboard_core: decimation, frame queues, login, request validation, health, review.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <nlohmann/json.hpp>

#include "talus/config.hpp"
#include "talus/dashboard/auth.hpp"
#include "talus/dashboard/dashboard_config.hpp"
#include "talus/dashboard/frame_queue.hpp"
#include "talus/dashboard/health.hpp"
#include "talus/dashboard/live_model.hpp"
#include "talus/dashboard/minmax_decimator.hpp"
#include "talus/dashboard/request.hpp"
#include "talus/dashboard/trial.hpp"

using namespace talus::dashboard;
using nlohmann::json;
namespace fs = std::filesystem;

// ------------------------------------------------------------------ decimation

TEST(MinMaxDecimator, KeepsAOneSampleSpikeInItsColumn) {
  MinMaxDecimator d(10'000'000, 100);  // 10 ms columns
  for (int i = 0; i < 1000; ++i) {     // 1 s at 1 kHz
    const double v = i == 537 ? 50.0 : (i == 538 ? -7.0 : std::sin(i * 0.01));
    d.add(int64_t(i) * 1'000'000, v);
  }
  std::vector<Column> out;
  d.take(out);
  ASSERT_EQ(out.size(), 99u);  // the 100th column is still open
  const Column& spike = out[53];
  EXPECT_EQ(spike.t_ns, 530'000'000);
  EXPECT_EQ(spike.max, 50.0);
  EXPECT_EQ(spike.min, -7.0);
  EXPECT_EQ(spike.count, 10u);
  for (const auto& c : out) {
    if (&c != &spike) {
      EXPECT_LE(c.max, 1.0);
    }
  }
}

TEST(MinMaxDecimator, DropsTheOldestColumnsNobodyTookAndCountsThem) {
  MinMaxDecimator d(1000, 4);
  for (int i = 0; i < 10; ++i) d.add(i * 1000, i);
  std::vector<Column> out;
  EXPECT_EQ(d.take(out), 4u);
  EXPECT_EQ(d.dropped_columns(), 5u);
  EXPECT_EQ(out.front().t_ns, 5000);
  EXPECT_EQ(out.back().t_ns, 8000);
  EXPECT_EQ(d.take(out), 0u);
}

TEST(MinMaxDecimator, FlushClosesTheLastColumnOfAStoppedStreamAndCountsNonFinite) {
  MinMaxDecimator d(1000, 8);
  d.add(100, 1.0);
  d.add(200, std::numeric_limits<double>::quiet_NaN());
  d.add(300, -1.0);
  std::vector<Column> out;
  d.flush_before(999);
  EXPECT_EQ(d.take(out), 0u);
  d.flush_before(1000);
  ASSERT_EQ(d.take(out), 1u);
  EXPECT_EQ(out[0].min, -1.0);
  EXPECT_EQ(out[0].max, 1.0);
  EXPECT_EQ(out[0].non_finite, 1u);
  // A late sample (another writer's clock) folds into the open column, never reorders.
  d.add(5000, 3.0);
  d.add(4000, 9.0);
  d.flush_before(10000);
  out.clear();
  ASSERT_EQ(d.take(out), 1u);
  EXPECT_EQ(out[0].t_ns, 5000);
  EXPECT_EQ(out[0].max, 9.0);
}

TEST(Decimate, ReviewWindowKeepsExtremesPerColumn) {
  std::vector<int64_t> t;
  std::vector<double> v;
  for (int i = 0; i < 10000; ++i) {
    t.push_back(int64_t(i) * 1'000'000);
    v.push_back(i == 4321 ? 100.0 : 0.0);
  }
  const auto cols = decimate(t, v, 0, 10'000'000'000, 500);
  ASSERT_EQ(cols.size(), 500u);
  int spikes = 0;
  for (const auto& c : cols) spikes += c.max == 100.0;
  EXPECT_EQ(spikes, 1);
  const auto part = decimate(t, v, 4'000'000'000, 5'000'000'000, 10);
  ASSERT_EQ(part.size(), 10u);
  EXPECT_EQ(part[3].max, 100.0);
  EXPECT_TRUE(decimate(t, v, 5, 5, 10).empty());
}

// ------------------------------------------------------------------ frame queue

namespace {
Frame frame(FrameKind k, const std::string& text, const std::string& key = "") {
  return Frame{k, key, std::make_shared<const std::string>(text), false};
}
}  // namespace

TEST(FrameQueue, ASlowClientLosesPlotFramesNotControlFrames) {
  FrameQueue q(4, 1 << 20);
  EXPECT_EQ(q.push(frame(FrameKind::Control, "ack1")), FrameQueue::Push::Queued);
  for (int i = 0; i < 10; ++i) q.push(frame(FrameKind::Droppable, "plot" + std::to_string(i)));
  EXPECT_EQ(q.size(), 4u);
  EXPECT_EQ(q.dropped(), 7u);
  EXPECT_EQ(*q.pop().data, "ack1");
  EXPECT_EQ(*q.pop().data, "plot7");
}

TEST(FrameQueue, AcknowledgementsGoAheadOfQueuedPlotFramesInTheirOwnOrder) {
  FrameQueue q(16, 1 << 20);
  q.push(frame(FrameKind::Droppable, "plot1"));
  q.push(frame(FrameKind::Control, "event1"));
  q.push(frame(FrameKind::Droppable, "plot2"));
  q.push(frame(FrameKind::Droppable, "plot3"));
  q.push(frame(FrameKind::Control, "ack-estop"));
  q.push(frame(FrameKind::Keyed, "status", "status"));
  std::vector<std::string> order;
  while (!q.empty()) order.push_back(*q.pop().data);
  EXPECT_EQ(order, (std::vector<std::string>{"event1", "ack-estop", "status", "plot1", "plot2", "plot3"}));
}

TEST(FrameQueue, KeyedFramesReplaceTheQueuedOneWithTheSameKey) {
  FrameQueue q(8, 1 << 20);
  q.push(frame(FrameKind::Keyed, "status DISARMED", "status"));
  q.push(frame(FrameKind::Control, "event"));
  EXPECT_EQ(q.push(frame(FrameKind::Keyed, "status ESTOPPED", "status")), FrameQueue::Push::Replaced);
  EXPECT_EQ(q.size(), 2u);
  EXPECT_EQ(*q.pop().data, "status ESTOPPED");
}

TEST(FrameQueue, OverflowOfControlFramesIsReportedAndBytesAreBounded) {
  FrameQueue q(3, 100);
  EXPECT_EQ(q.push(frame(FrameKind::Control, std::string(60, 'a'))), FrameQueue::Push::Queued);
  EXPECT_EQ(q.push(frame(FrameKind::Droppable, std::string(30, 'p'))), FrameQueue::Push::Queued);
  // 60 + 30 + 20 > 100: the plot frame makes room.
  EXPECT_EQ(q.push(frame(FrameKind::Control, std::string(20, 'b'))), FrameQueue::Push::DroppedOldest);
  EXPECT_LE(q.bytes(), 100u);
  EXPECT_EQ(q.push(frame(FrameKind::Control, std::string(30, 'c'))), FrameQueue::Push::Overflow);
  EXPECT_EQ(q.push(frame(FrameKind::Droppable, std::string(500, 'x'))), FrameQueue::Push::DroppedNew);
  EXPECT_EQ(q.push(frame(FrameKind::Control, std::string(500, 'x'))), FrameQueue::Push::Overflow);
}

// ------------------------------------------------------------------ auth

TEST(Auth, HashesAreSaltedArgon2idAndVerify) {
  const std::string a = auth::hash_password("correct horse");
  const std::string b = auth::hash_password("correct horse");
  EXPECT_EQ(a.rfind("$argon2id$", 0), 0u) << a;
  EXPECT_NE(a, b);  // a fresh salt each time
  EXPECT_TRUE(auth::verify_password(a, "correct horse"));
  EXPECT_FALSE(auth::verify_password(a, "correct horsf"));
  EXPECT_FALSE(auth::verify_password("", "x"));
  EXPECT_FALSE(auth::verify_password("$argon2id$garbage", "x"));
  EXPECT_EQ(a.find("correct"), std::string::npos);
}

TEST(Auth, UsersFileRoundTripsAndErrorsNameFileLineKey) {
  auth::UserStore s;
  s.set("alice", auth::hash_password("password1"));
  s.set("bob", auth::hash_password("password2"));
  const auto back = auth::UserStore::parse(s.to_yaml(), "users.yaml");
  ASSERT_EQ(back.users().size(), 2u);
  EXPECT_TRUE(auth::verify_password(back.find("bob")->hash, "password2"));
  EXPECT_TRUE(auth::UserStore::parse("users: []\n", "u.yaml").users().empty());
  try {
    auth::UserStore::parse("users:\n  - name: carol\n    hash: plaintext\n", "u.yaml");
    FAIL();
  } catch (const talus::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("u.yaml:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("hash"), std::string::npos) << e.what();
  }
  EXPECT_THROW(auth::UserStore::parse("users: []\npasswords: 1\n", "u.yaml"), talus::config::ConfigError);
  EXPECT_THROW(auth::UserStore::parse("users:\n  - name: \"bad name\"\n    hash: x\n", "u.yaml"),
               talus::config::ConfigError);
  const auto dir = fs::temp_directory_path() / ("talus-users-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto file = (dir / "users.yaml").string();
  s.save(file);
  EXPECT_EQ(fs::status(file).permissions() & fs::perms::others_read, fs::perms::none);
  EXPECT_EQ(auth::UserStore::load(file).users().size(), 2u);
  EXPECT_TRUE(auth::UserStore::load((dir / "missing.yaml").string()).users().empty());
  fs::remove_all(dir);
}

TEST(LoginLimiter, DelaysGrowAfterTheFreeAttemptsAndASuccessClears) {
  auth::LoginLimiter::Params p;
  p.free_attempts = 3;
  p.base_delay_ns = 1'000;
  p.max_delay_ns = 8'000;
  p.window_ns = 1'000'000;
  auth::LoginLimiter l(p);
  int64_t t = 0;
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(l.wait_ns("alice", t), 0);
    l.failure("alice", t);
  }
  EXPECT_EQ(l.wait_ns("alice", t), 0);
  l.failure("alice", t);  // third: 1 us
  EXPECT_EQ(l.wait_ns("alice", t), 1'000);
  t += 1'000;
  l.failure("alice", t);  // 2 us
  EXPECT_EQ(l.wait_ns("alice", t), 2'000);
  for (int i = 0; i < 10; ++i) l.failure("alice", t);
  EXPECT_EQ(l.wait_ns("alice", t), 8'000);  // capped
  EXPECT_EQ(l.wait_ns("bob", t), 0);
  l.success("alice");
  EXPECT_EQ(l.wait_ns("alice", t), 0);
  // Old failures are forgotten after the window.
  for (int i = 0; i < 5; ++i) l.failure("eve", t);
  EXPECT_GT(l.wait_ns("eve", t), 0);
  EXPECT_EQ(l.wait_ns("eve", t + 2'000'000), 0);
}

TEST(LoginLimiter, FixedCapacityForgetsTheOldestKey) {
  auth::LoginLimiter::Params p;
  p.capacity = 3;
  p.free_attempts = 1;
  auth::LoginLimiter l(p);
  for (int i = 0; i < 10; ++i) l.failure("k" + std::to_string(i), i);
  EXPECT_EQ(l.size(), 3u);
  EXPECT_GT(l.wait_ns("k9", 9), 0);
  EXPECT_EQ(l.wait_ns("k0", 9), 0);
}

TEST(SessionTable, TokensExpireWhenIdleOrOldAndCapacityIsFixed) {
  auth::SessionTable s(2, 100, 1000);
  s.create("t1", "alice", 0);
  EXPECT_EQ(s.user_of("t1", 50).value_or(""), "alice");
  EXPECT_EQ(s.user_of("t1", 140).value_or(""), "alice");  // used at 50: idle 90
  EXPECT_FALSE(s.user_of("t1", 300).has_value());         // idle 160
  EXPECT_FALSE(s.user_of("", 0).has_value());
  s.create("a", "alice", 1000);
  for (int i = 1; i <= 9; ++i) EXPECT_TRUE(s.user_of("a", 1000 + i * 99).has_value());
  EXPECT_FALSE(s.user_of("a", 2001).has_value());  // max age
  s.create("x", "x", 3000);
  s.create("y", "y", 3001);
  s.user_of("x", 3002);
  s.create("z", "z", 3003);  // full: y (least recently used) goes
  EXPECT_EQ(s.size(), 2u);
  EXPECT_FALSE(s.user_of("y", 3004).has_value());
  EXPECT_TRUE(s.user_of("x", 3004).has_value());
  s.remove("x");
  EXPECT_FALSE(s.user_of("x", 3005).has_value());
  EXPECT_EQ(auth::new_token().size(), 64u);
  EXPECT_NE(auth::new_token(), auth::new_token());
}

// ------------------------------------------------------------------ requests

TEST(Requests, EstopNeedsNothingAndArmNeedsTokenAndConfirmation) {
  auto e = parse_request(R"({"op":"estop","id":7})");
  ASSERT_TRUE(e.request) << e.error;
  EXPECT_EQ(e.request->op, Op::Estop);
  EXPECT_EQ(e.request->id, 7u);
  EXPECT_FALSE(needs_session(Op::Estop));
  EXPECT_TRUE(needs_session(Op::Arm));
  EXPECT_TRUE(needs_session(Op::Reset));
  EXPECT_TRUE(needs_session(Op::SelectLaw));
  auto a = parse_request(R"({"op":"arm","id":1,"token":"abc"})");
  EXPECT_FALSE(a.request);
  EXPECT_NE(a.error.find("confirm"), std::string::npos);
  auto ok = parse_request(R"({"op":"arm","id":1,"token":"abc","confirm":true})");
  ASSERT_TRUE(ok.request) << ok.error;
  EXPECT_EQ(ok.request->token, "abc");
  EXPECT_FALSE(parse_request(R"({"op":"arm","id":1,"confirm":true})").request);  // no token
}

TEST(Requests, MalformedUnknownAndOversizedAreRefusedWithAReason) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"not json", "not JSON"},
      {"[1,2]", "object"},
      {R"({"id":1})", "missing 'op'"},
      {R"({"op":"fly","id":3})", "unknown op"},
      {R"({"op":"estop","id":-1})", "'id'"},
      {R"({"op":"estop","id":1,"extra":1})", "no field 'extra'"},
      {R"({"op":"login","id":1,"user":"a"})", "needs 'password'"},
      {R"({"op":"login","id":1,"user":5,"password":"x"})", "must be a string"},
      {R"({"op":"disarm","id":1,"token":"t","reason":")" + std::string(200, 'r') + "\"}", "longer than"},
      {R"({"op":"law","id":1,"token":"t","law":"magic","device":"left"})", "unknown law"},
      {R"({"op":"law","id":1,"token":"t","law":"pid","device":"middle"})", "unknown device"},
      {R"({"op":"reset","id":1,"token":"t\u0001"})", "control character"},
      {std::string(5000, ' '), "exceeds"},
  };
  for (const auto& [text, why] : bad) {
    const auto r = parse_request(text, 4096);
    EXPECT_FALSE(r.request) << text;
    EXPECT_NE(r.error.find(why), std::string::npos) << text << " -> " << r.error;
  }
  const auto r = parse_request(R"({"op":"fly","id":3})");
  EXPECT_EQ(r.id, 3u);  // the answer can still name the request
  // Deep nesting is just refused (no recursion limits to hit).
  EXPECT_FALSE(parse_request(std::string(2000, '[') + std::string(2000, ']')).request);
}

// ------------------------------------------------------------------ health

TEST(HealthTable, AProcessTurnsDeadAfterTheStaleTimeAndRatesAreMeasured) {
  HealthTable h(8, 500'000'000, 10'000'000'000);
  HeartbeatInfo hb;
  hb.role = "controller";
  hb.instance = "left";
  hb.pid = 42;
  for (int i = 0; i <= 20; ++i) {  // 10 Hz for 2 s, 1000 cycles/s
    hb.counter = i + 1;
    hb.cycles = uint64_t(i) * 100;
    h.update(hb, int64_t(i) * 100'000'000);
  }
  auto rows = h.rows(2'100'000'000LL);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_TRUE(rows[0].alive);
  EXPECT_NEAR(rows[0].heartbeat_hz, 10.0, 0.1);
  EXPECT_NEAR(rows[0].tick_hz, 1000.0, 1.0);
  rows = h.rows(2'600'000'000LL);
  EXPECT_FALSE(rows[0].alive);
  // Restarted (new pid): the dead row is replaced.
  hb.pid = 43;
  hb.counter = 1;
  h.update(hb, 3'000'000'000LL);
  rows = h.rows(3'000'000'000LL);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].last.pid, 43u);
  EXPECT_TRUE(h.rows(14'000'000'000LL).empty());  // forgotten
}

// A sender whose clock is 12 ms behind ours, with 0.2-0.9 ms of network delay: the offset is
// the smallest difference per window (12.2 ms), and the health frame flags it beyond the bound.
TEST(HealthTable, TheSendersClockOffsetIsTheSmallestDifferencePerWindow) {
  HealthTable h(8, 500'000'000, 10'000'000'000);
  HeartbeatInfo hb;
  hb.role = "bridge";
  hb.instance = "left";
  hb.host = "rig";
  hb.pid = 7;
  const int64_t real0 = 1'800'000'000'000'000'000;
  for (int i = 0; i <= 25; ++i) {
    hb.counter = i + 1;
    const int64_t sent_ours = real0 + int64_t(i) * 100'000'000;  // when it was sent, by our clock
    hb.publish_time_ns = sent_ours - 12'000'000;                 // its clock is 12 ms behind
    const int64_t delay = 200'000 + (i % 8) * 100'000;
    h.update(hb, int64_t(i) * 100'000'000, sent_ours + delay);
  }
  auto rows = h.rows(2'500'000'000LL);
  ASSERT_EQ(rows.size(), 1u);
  ASSERT_TRUE(rows[0].clock_offset_known);
  EXPECT_NEAR(rows[0].clock_offset_ns * 1e-6, 12.2, 0.001);
  hb.publish_time_ns = 0;  // no stamp (an old sender): nothing is concluded from it
  HealthTable fresh(8, 500'000'000, 10'000'000'000);
  fresh.update(hb, 0, real0);
  EXPECT_FALSE(fresh.rows(0)[0].clock_offset_known);

  ModelParams p;
  p.max_clock_offset_ns = 5'000'000;
  LiveModel m(p);
  talus::msg::Heartbeat beat;
  beat.role(talus::msg::ROLE_BRIDGE);
  beat.instance("left");
  beat.host("rig");
  beat.pid(7);
  beat.counter(1);
  beat.publish_time_ns(real0 - 12'000'000);
  m.on_heartbeat(beat, 0, real0);
  beat.host("operator");
  beat.pid(8);
  beat.publish_time_ns(real0 - 300'000);
  m.on_heartbeat(beat, 0, real0);
  const auto frame = nlohmann::json::parse(m.health_frame(0));
  ASSERT_EQ(frame["rows"].size(), 2u);
  for (const auto& r : frame["rows"]) {
    const bool off = r["host"] == "rig";
    EXPECT_EQ(r["clock_offset_exceeded"].get<bool>(), off) << r.dump();
    EXPECT_NEAR(r["clock_offset_ms"].get<double>(), off ? 12.0 : 0.3, 1e-6);
  }
  EXPECT_EQ(frame["max_clock_offset_ms"].get<double>(), 5.0);
}

// ------------------------------------------------------------------ live model

TEST(LiveModel, PlotFramesCarryMinMaxColumnsAndStatusNamesTheLatchedTrip) {
  ModelParams p;
  p.column_ns = 10'000'000;
  p.window_columns = 100;
  LiveModel m(p);
  const int64_t t0 = 1'700'000'000'000'000'000;
  talus::msg::SensorSample s;
  s.device_id(talus::msg::DEVICE_LEFT);
  for (int i = 0; i < 100; ++i) {
    s.sequence_number(i + 1);
    s.publish_time_ns(t0 + int64_t(i) * 1'000'000);
    s.motor_current_a(i == 55 ? 9.5 : 0.1);
    m.on_sample(s);
  }
  const json f = json::parse(m.plot_frame(t0 + 200'000'000));
  ASSERT_EQ(f["t"], "plot");
  const auto& cols = f["d"]["left"]["motor_current_a"];
  ASSERT_EQ(cols.size(), 10u);
  EXPECT_EQ(cols[5][2].get<double>(), 9.5);
  EXPECT_EQ(cols[4][2].get<double>(), 0.1);
  EXPECT_TRUE(m.plot_frame(t0 + 300'000'000).empty());  // nothing new

  EXPECT_TRUE(m.status_frame().empty());
  talus::msg::SafetyStatus st;
  st.state(talus::msg::SAFETY_STATE_TRIPPED);
  talus::msg::Trip trip;
  trip.reason(talus::msg::TRIP_MOTOR_CURRENT_PEAK);
  trip.value(9.5);
  trip.limit(6.0);
  trip.detail("motor current 9.5 A > 6.0 A");
  st.latched_trips().push_back(trip);
  st.limits().motor_current_peak_a(6.0);
  m.on_status(st, "rig");
  EXPECT_TRUE(m.status_changed_since_last_frame());
  EXPECT_FALSE(m.status_changed_since_last_frame());
  const json j = json::parse(m.status_frame());
  EXPECT_EQ(j["state"], "TRIPPED");
  EXPECT_EQ(j["latched"][0]["reason"], "MOTOR_CURRENT_PEAK");
  EXPECT_EQ(j["latched"][0]["value"], 9.5);
  EXPECT_EQ(j["limits"]["motor_current_peak_a"], 6.0);
  // The snapshot replays the window for a page that connects now.
  const json snap = json::parse(m.snapshot_frame(0));
  EXPECT_EQ(snap["plots"]["left"]["motor_current_a"].size(), 10u);
}

TEST(LiveModel, ResponsesNameTheOperatorOfTheRequestAndResendsShowOnce) {
  LiveModel m(ModelParams{});
  talus::msg::OperatorRequest rq;
  rq.request_id(5);
  rq.origin("talus-dashboard@rig");
  rq.operator_id("alice");
  m.on_request(rq);
  talus::msg::OperatorResponse rs;
  rs.request_id(5);
  rs.origin("talus-dashboard@rig");
  rs.command(talus::msg::OPERATOR_ARM);
  rs.accepted(true);
  rs.resulting_state(talus::msg::SAFETY_STATE_ARMED);
  m.on_response(rs);
  m.on_response(rs);  // the supervisor answers a resend again
  const auto ev = m.take_event_frames();
  ASSERT_EQ(ev.size(), 1u);
  const json j = json::parse(ev[0]);
  EXPECT_EQ(j["operator"], "alice");
  EXPECT_EQ(j["command"], "ARM");
  EXPECT_EQ(j["state"], "ARMED");
}

// ------------------------------------------------------------------ config and trials

TEST(DashboardConfig, ShippedFileLoadsAndMistakesNameFileLineKey) {
  const auto c = load_dashboard_config(std::string(TALUS_SOURCE_DIR) + "/config/dashboard.yaml");
  EXPECT_EQ(c.address, "127.0.0.1");  // localhost by default
  EXPECT_FALSE(c.tls);
  EXPECT_GE(c.frame_hz, 30.0);
  using talus::config::ConfigNode;
  auto err = [](const std::string& text) {
    try {
      parse_dashboard_config(ConfigNode::load_string(text, "d.yaml"));
    } catch (const talus::config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err("dashboard:\n  listen:\n    port: 70000\n").find("d.yaml:3"), std::string::npos);
  EXPECT_NE(err("dashboard:\n  listn: {}\n").find("listn"), std::string::npos);
  EXPECT_NE(err("dashboard:\n  plot:\n    frame_hz: fast\n").find("frame_hz"), std::string::npos);
  EXPECT_NE(err("dashboard:\n  tls:\n    enabled: true\n").find("certificate"), std::string::npos);
}

TEST(Trials, OnlyRecordingsInsideTheTrialsFolderResolve) {
  const auto dir = fs::temp_directory_path() / ("talus-trials-" + std::to_string(::getpid()));
  fs::create_directories(dir / "2026-a-demo");
  std::ofstream(dir / "2026-a-demo" / "demo.mcap") << "x";
  std::ofstream(dir / "notes.txt") << "x";
  std::ofstream(fs::temp_directory_path() / "outside.mcap") << "x";
  const auto list = list_trials(dir.string());
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].path, "2026-a-demo/demo.mcap");
  EXPECT_NEAR(static_cast<double>(list[0].mtime_s), static_cast<double>(time(nullptr)), 600.0);  // Unix seconds
  EXPECT_FALSE(resolve_trial(dir.string(), "2026-a-demo/demo.mcap").empty());
  EXPECT_TRUE(resolve_trial(dir.string(), "../outside.mcap").empty());
  EXPECT_TRUE(resolve_trial(dir.string(), (fs::temp_directory_path() / "outside.mcap").string()).empty());
  EXPECT_TRUE(resolve_trial(dir.string(), "notes.txt").empty());
  fs::create_symlink(fs::temp_directory_path() / "outside.mcap", dir / "link.mcap");
  EXPECT_TRUE(resolve_trial(dir.string(), "link.mcap").empty());  // a link out of the folder
  fs::remove_all(dir);
}
