// talus-record, talus-replay, talus-export and talus-mcap as real processes over real DDS
// (a DDS domain of their own per test): live recording checked field by field, kill -9
// recovery, write failures announced on talus/heartbeat, black-box windows, exact replay,
// CSV export and clear errors for bad files.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "child_process.hpp"
#include "contract_samples.hpp"
#include "talus/bus.hpp"
#include "talus/clock.hpp"
#include "talus/mcap/contracts.hpp"
#include "talus/mcap/reader.hpp"
#include "talus/mcap/writer.hpp"
#include "talus/system_config.hpp"
#include "talus/topics.hpp"
#include "talus/wire.hpp"

using namespace talus;
using namespace talus::testing;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

class TempDir {
 public:
  explicit TempDir(const std::string& name) : path_("/tmp/talus-record-test-" + std::to_string(getpid()) + "-" + name) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string operator/(const std::string& f) const { return path_ + "/" + f; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string read_text(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Decodes every message of `r` with the generated types and compares it with fill(index).
// Returns messages compared per topic; the recorder's own heartbeats are skipped.
std::map<std::string, std::pair<uint64_t, uint64_t>> g_index_span;  // topic -> (lowest, highest index)

std::map<std::string, uint64_t> compare_with_contract_samples(mcap::McapReader& r) {
  std::map<std::string, uint64_t> per_topic;
  g_index_span.clear();
  auto cur = r.messages();
  mcap::MessageView m;
  auto same = [&](auto got) {
    talus::wire::decode(m, got);
    decltype(got) want;
    fill(want, index_of(got));
    EXPECT_TRUE(got == want) << m.channel->topic << " #" << index_of(got) << " differs from what was published";
    ++per_topic[m.channel->topic];
    auto [it, fresh] = g_index_span.emplace(m.channel->topic, std::make_pair(index_of(got), index_of(got)));
    if (!fresh) {
      it->second.first = std::min(it->second.first, index_of(got));
      it->second.second = std::max(it->second.second, index_of(got));
    }
  };
  while (cur.next(m)) {
    const std::string& t = m.schema->name;
    if (t == "talus::msg::SensorSample") same(msg::SensorSample{});
    else if (t == "talus::msg::ActuatorCommand") same(msg::ActuatorCommand{});
    else if (t == "talus::msg::ControllerState") same(msg::ControllerState{});
    else if (t == "talus::msg::SafetyStatus") same(msg::SafetyStatus{});
    else if (t == "talus::msg::SafetyEvent") same(msg::SafetyEvent{});
    else if (t == "talus::msg::OperatorRequest") same(msg::OperatorRequest{});
    else if (t == "talus::msg::OperatorResponse") same(msg::OperatorResponse{});
    else if (t == "talus::msg::Heartbeat") {
      msg::Heartbeat hb;
      talus::wire::decode(m, hb);
      if (hb.role() == msg::ROLE_RECORDER) {
        ++per_topic["(recorder heartbeat)"];
        continue;
      }
      same(msg::Heartbeat{});
    } else {
      ADD_FAILURE() << "unexpected schema " << t;
    }
  }
  return per_topic;
}

const mcap::Metadata* find_metadata(const std::vector<mcap::Metadata>& md, const std::string& name) {
  for (const auto& m : md) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

// Records talus-contract-probe for a few seconds into `file`.
void record_probe(const std::map<std::string, std::string>& env, const std::string& file,
                  std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {bin("talus-record"), "--output", file, "--duration", "5.5"};
  args.insert(args.end(), extra.begin(), extra.end());
  ChildProcess rec(args, env);
  std::this_thread::sleep_for(1500ms);
  ChildProcess pub({bin("talus-contract-probe"), "publish", "--seconds", "2.5"}, env);
  ASSERT_EQ(pub.wait(30s), 0) << pub.output();
  ASSERT_EQ(rec.wait(30s), 0) << rec.output();
}

// A participant in the test process, on the test's domain.
SystemConfig test_system(const std::map<std::string, std::string>& env) {
  return load_system_config(std::string(TALUS_SOURCE_DIR) + "/config/talus.yaml", std::stoi(env.at("TALUS_DOMAIN_ID")));
}

// Waits for an unhealthy ROLE_RECORDER heartbeat; returns its status text ("" if none came).
std::string wait_unhealthy_recorder(bus::Reader<msg::Heartbeat>& reader, std::chrono::seconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  msg::Heartbeat hb;
  while (std::chrono::steady_clock::now() < end) {
    reader.wait(100ms);
    while (reader.take(hb)) {
      if (hb.role() == msg::ROLE_RECORDER && !hb.healthy()) return hb.status_text().to_string();
    }
  }
  return "";
}

}  // namespace

TEST(Record, LiveTrialIsRecordedFieldByFieldAndExports) {
  TempDir dir("live");
  const auto env = test_env(unique_domain_id());
  const std::string file = dir / "live.mcap";
  record_probe(env, file, {"--subject", "S-gtest", "--weight", "80", "--law", "pid", "--gain", "kp=3"});

  mcap::McapReader r(file);
  const auto problems = mcap::validate(r);
  EXPECT_TRUE(problems.empty()) << problems.front();
  EXPECT_EQ(r.header().profile, "");
  for (const auto& [id, c] : r.channels()) {
    EXPECT_EQ(c.message_encoding, "cdr");
    const auto& s = r.schemas().at(c.schema_id);
    EXPECT_EQ(s.encoding, "omgidl");
    EXPECT_EQ(s.data, mcap::contracts::find(s.name)->idl);
    EXPECT_EQ(c.metadata.count("qos"), 1u) << c.topic;
  }
  const auto per_topic = compare_with_contract_samples(r);
  for (const auto& t : topics::all({msg::DEVICE_LEFT, msg::DEVICE_RIGHT})) {
    EXPECT_GE(per_topic.count(t.name) ? per_topic.at(t.name) : 0, 20u) << t.name;
  }
  EXPECT_GE(per_topic.at("(recorder heartbeat)"), 20u);

  const auto md = r.metadata();
  const auto* trial = find_metadata(md, "trial");
  ASSERT_NE(trial, nullptr);
  EXPECT_EQ(trial->metadata.at("subject_id"), "S-gtest");
  EXPECT_EQ(std::stod(trial->metadata.at("subject_weight_kg")), 80.0);
  EXPECT_EQ(trial->metadata.at("law"), "pid");
  EXPECT_EQ(trial->metadata.at("gain.kp"), "3");
  EXPECT_EQ(trial->metadata.at("devices"), "left:series_elastic");
  const auto* cfg = find_metadata(md, "config");
  ASSERT_NE(cfg, nullptr);
  EXPECT_EQ(cfg->metadata.at("talus.yaml"), read_text(std::string(TALUS_SOURCE_DIR) + "/config/talus.yaml"));
  EXPECT_EQ(cfg->metadata.count("record.yaml"), 1u);
  EXPECT_NE(find_metadata(md, "version"), nullptr);
  ASSERT_NE(find_metadata(md, "operator_events"), nullptr);
  const auto* end = find_metadata(md, "trial_end");
  ASSERT_NE(end, nullptr);
  // Every drop is accounted for per topic; on reliable topics nothing may go missing.
  std::string drops;
  for (const auto& [k, v] : end->metadata) {
    if (k.size() > 8 && k.compare(k.size() - 8, 8, ".dropped") == 0 && v != "0") drops += " " + k + "=" + v;
  }
  for (const auto& t : topics::all({msg::DEVICE_LEFT, msg::DEVICE_RIGHT})) {
    // KEEP_LAST 1 writers (sensor, command, state, safety) replace a sample a stalled reader
    // has not taken yet; those losses are counted, checked below. Deeper histories lose nothing.
    if (t.qos == QosClass::Sensor || t.qos == QosClass::Command || t.qos == QosClass::State ||
        t.qos == QosClass::Safety) {
      continue;
    }
    EXPECT_EQ(end->metadata.count(t.name + ".dropped") ? end->metadata.at(t.name + ".dropped") : "0", "0") << t.name;
  }
  // The recorder's count is exact: what is missing between the first and last sequence number.
  for (const auto& t : topics::all({msg::DEVICE_LEFT, msg::DEVICE_RIGHT})) {
    if (t.qos == QosClass::Operator || t.qos == QosClass::Heartbeat || t.name == topics::operator_response().name)
      continue;
    const auto [lo, hi] = g_index_span.at(t.name);
    EXPECT_EQ(std::to_string(hi - lo + 1 - per_topic.at(t.name)), end->metadata.at(t.name + ".dropped")) << t.name;
  }
  if (!drops.empty()) std::cout << "drops under load (KEEP_LAST 1 writers):" << drops << "\n";

  // Export: one CSV per topic, dotted columns, values as recorded.
  ChildProcess ex({bin("talus-export"), file, "--out", dir / "csv"}, env);
  ASSERT_EQ(ex.wait(60s), 0) << ex.output();
  std::ifstream csv(dir / "csv/talus__right__sensor_sample.csv");
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  std::vector<std::string> names, cells;
  for (std::stringstream h(header); std::getline(h, names.emplace_back(), ',');) {
  }
  for (std::stringstream c(row); std::getline(c, cells.emplace_back(), ',');) {
  }
  auto cell = [&](const std::string& n) {
    for (std::size_t i = 0; i < names.size() && i < cells.size(); ++i) {
      if (names[i] == n) return cells[i];
    }
    return std::string("(no column ") + n + ")";
  };
  msg::SensorSample want;
  fill(want, std::stoull(cell("sequence_number")));
  EXPECT_EQ(std::stod(cell("truth.heel_position_m")), want.truth().heel_position_m());
  EXPECT_EQ(std::stoll(cell("hw_time_ns")), want.hw_time_ns());
  EXPECT_EQ(cell("output_gate"), "GATE_SUPERVISOR_STALE");
  EXPECT_EQ(cell("valid.spring"), "0");
  uint64_t rows = 0;
  for (std::string l; std::getline(csv, l);) ++rows;
  EXPECT_EQ(rows + 1, per_topic.at(topics::sensor_sample(msg::DEVICE_RIGHT).name));
  const std::string cols = read_text(dir / "csv/columns.csv");
  EXPECT_NE(cols.find("talus__right__sensor_sample.csv,truth.heel_position_m,m,double"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "csv/load_trial.m"));
  EXPECT_NE(read_text(dir / "csv/metadata.json").find("S-gtest"), std::string::npos);

  ChildProcess check({bin("talus-mcap"), "check", file}, env);
  EXPECT_EQ(check.wait(30s), 0) << check.output();
}

// Two publishers of one topic at once (a second bridge started by mistake, or a restart): each
// writer's sequence is followed on its own, so neither's numbers count as the other's gaps (a
// lab run with two bridges on one device once reported 80 M "dropped" samples).
TEST(Record, TwoWritersOnOneTopicAreTwoSequencesNotGaps) {
  TempDir dir("two");
  const auto env = test_env(unique_domain_id());
  const std::string file = dir / "two.mcap";
  ChildProcess rec({bin("talus-record"), "--output", file, "--duration", "6"}, env);
  std::this_thread::sleep_for(1500ms);
  ChildProcess first({bin("talus-contract-probe"), "publish", "--seconds", "3.5"}, env);
  std::this_thread::sleep_for(1500ms);  // the second one's numbers run ~1.5 s behind the first's
  ChildProcess second({bin("talus-contract-probe"), "publish", "--seconds", "2"}, env);
  ASSERT_EQ(first.wait(30s), 0) << first.output();
  ASSERT_EQ(second.wait(30s), 0) << second.output();
  ASSERT_EQ(rec.wait(30s), 0) << rec.output();

  mcap::McapReader r(file);
  const auto md = r.metadata();
  const auto* end = find_metadata(md, "trial_end");
  ASSERT_NE(end, nullptr);
  const std::string event = topics::safety_event().name;  // reliable, 1000 deep: nothing may be lost
  std::string keys;
  for (const auto& [k, v] : end->metadata) keys += " " + k + "=" + v;
  ASSERT_EQ(end->metadata.count(event + ".writers"), 1u) << keys;
  EXPECT_EQ(end->metadata.at(event + ".writers"), "2");
  EXPECT_EQ(end->metadata.at(event + ".dropped"), "0");
  EXPECT_EQ(end->metadata.at(event + ".sequence_restarts"), "0");
  EXPECT_EQ(end->metadata.at(topics::sensor_sample(msg::DEVICE_LEFT).name + ".writers"), "2");
  EXPECT_EQ(end->metadata.at(topics::sensor_sample(msg::DEVICE_LEFT).name + ".sequence_restarts"), "0");
}

// A recorder that joins a reliable, transient-local writer late gets its history as repairs
// while live samples flow (Fast DDS handed a demo's recorder controller_state 3..10, then 1, 2;
// not reproduced on demand here: the reordering itself is unit-tested in reorder_test.cpp); the
// file must carry each writer's samples in sequence order, from the first, without a gap.
TEST(Record, ALateRecorderWritesTheHistoryInSequenceOrder) {
  TempDir dir("late");
  const auto env = test_env(unique_domain_id());
  const std::string file = dir / "late.mcap";
  const SystemConfig sys = test_system(env);
  bus::Participant p(sys, "late-writer");
  auto w = p.writer(topics::controller_state(msg::DEVICE_LEFT));
  msg::ControllerState st;
  st.device_id(msg::DEVICE_LEFT);
  uint64_t n = 0;
  auto publish_for = [&](std::chrono::milliseconds d) {
    const auto end = std::chrono::steady_clock::now() + d;
    while (std::chrono::steady_clock::now() < end) {
      st.sequence_number(++n);
      w->write(st);
      std::this_thread::sleep_for(1ms);
    }
  };
  publish_for(300ms);
  ChildProcess rec({bin("talus-record"), "--output", file, "--duration", "4"}, env);
  publish_for(2500ms);
  ASSERT_EQ(rec.wait(30s), 0) << rec.output();

  mcap::McapReader r(file);
  auto cur = r.messages();
  mcap::MessageView m;
  std::vector<uint64_t> seen;
  uint32_t last_mcap_sequence = 0;
  uint64_t regressions = 0;
  while (cur.next(m)) {
    if (m.channel->topic != topics::controller_state(msg::DEVICE_LEFT).name) continue;
    msg::ControllerState got;
    talus::wire::decode(m, got);
    if (!seen.empty() && (got.sequence_number() <= seen.back() || m.header.sequence <= last_mcap_sequence))
      ++regressions;
    seen.push_back(got.sequence_number());
    last_mcap_sequence = m.header.sequence;
  }
  ASSERT_FALSE(seen.empty()) << rec.output();
  EXPECT_EQ(regressions, 0u) << "first " << seen.front() << ", " << seen.size() << " samples";
  EXPECT_EQ(seen.front(), 1u) << "the writer's history (1000 deep) starts at 1";
  EXPECT_EQ(seen.size(), seen.back() - seen.front() + 1) << "no gap";
}

TEST(Record, KillNineLosesAtMostTheLastSecondAndRecovers) {
  TempDir dir("kill");
  const auto env = test_env(unique_domain_id());
  const std::string file = dir / "killed.mcap";
  ChildProcess rec({bin("talus-record"), "--output", file}, env);
  std::this_thread::sleep_for(1500ms);
  ChildProcess pub({bin("talus-contract-probe"), "publish", "--seconds", "6"}, env);
  std::this_thread::sleep_for(3500ms);
  const int64_t killed_at = realtime_ns();
  rec.signal(SIGKILL);
  EXPECT_EQ(rec.wait(10s), 128 + SIGKILL);
  pub.stop();

  try {
    mcap::McapReader strict(file);
    ADD_FAILURE() << "a killed recording must not look complete";
  } catch (const mcap::FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("incomplete MCAP file"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("talus-mcap recover"), std::string::npos) << e.what();
  }
  ChildProcess fix({bin("talus-mcap"), "recover", file, dir / "recovered.mcap"}, env);
  ASSERT_EQ(fix.wait(60s), 0) << fix.output();
  mcap::McapReader r(dir / "recovered.mcap");
  EXPECT_TRUE(mcap::validate(r).empty());
  const auto per_topic = compare_with_contract_samples(r);
  EXPECT_GE(per_topic.at(topics::sensor_sample(msg::DEVICE_LEFT).name), 200u);  // ~2.5 s at 200 Hz before the kill
  uint64_t last = 0;
  auto cur = r.messages({topics::sensor_sample(msg::DEVICE_LEFT).name});
  mcap::MessageView m;
  while (cur.next(m)) last = std::max(last, m.header.log_time);
  // Chunks reach the file at least once a second (+ the loop's 50 ms wake-up).
  EXPECT_GE(static_cast<int64_t>(last), killed_at - 1'300'000'000) << "lost more than the last second";
  EXPECT_NE(find_metadata(r.metadata(), "trial"), nullptr);
  EXPECT_NE(find_metadata(r.metadata(), "recovery"), nullptr);
}

TEST(Record, UnwritablePathIsAnnouncedOnTheHeartbeat) {
  TempDir dir("unwritable");
  const auto env = test_env(unique_domain_id());
  std::ofstream(dir / "blocker") << "a file, not a folder";
  const std::string file = dir / "blocker/trials/x.mcap";
  bus::Participant p(test_system(env), "record-test");
  auto hb = p.reader(topics::heartbeat());
  ChildProcess rec({bin("talus-record"), "--output", file}, env);
  const std::string status = wait_unhealthy_recorder(*hb, 15s);
  EXPECT_NE(status.find("FAILED: cannot create folder " + dir.path() + "/blocker/trials"), std::string::npos) << status;
  EXPECT_EQ(rec.stop(), 1);
  EXPECT_NE(rec.output().find("RECORDING FAILED: cannot create folder"), std::string::npos) << rec.output();
}

TEST(Record, FullDiskIsAClearErrorAndAnEvent) {
  TempDir dir("full");
  const auto env = test_env(unique_domain_id());
  {
    ChildProcess rec({bin("talus-record"), "--output", "/dev/full", "--duration", "1"}, env);
    EXPECT_EQ(rec.wait(20s), 1);
    EXPECT_NE(rec.output().find("cannot write /dev/full: No space left on device (ENOSPC)"), std::string::npos)
        << rec.output();
  }
  // Mid-trial: the file size limit stands in for a disk that fills up while recording.
  bus::Participant p(test_system(env), "record-test");
  auto hb = p.reader(topics::heartbeat());
  const std::string file = dir / "filling.mcap";
  ChildProcess rec({"/usr/bin/prlimit", "--fsize=300000", bin("talus-record"), "--output", file}, env);
  std::this_thread::sleep_for(1500ms);
  ChildProcess pub({bin("talus-contract-probe"), "publish", "--seconds", "8"}, env);
  const std::string status = wait_unhealthy_recorder(*hb, 20s);
  EXPECT_NE(status.find("FAILED: cannot write " + file + ": File too large (EFBIG)"), std::string::npos) << status;
  pub.stop();
  EXPECT_EQ(rec.stop(), 1);
  // What reached the disk before is still readable.
  ChildProcess fix({bin("talus-mcap"), "recover", file, dir / "rescued.mcap"}, env);
  ASSERT_EQ(fix.wait(60s), 0) << fix.output();
  mcap::McapReader r(dir / "rescued.mcap");
  EXPECT_GT(r.statistics()->message_count, 100u);
}

TEST(Record, BlackBoxWritesTheSecondsAroundATrip) {
  TempDir dir("blackbox");
  const auto env = test_env(unique_domain_id());
  std::ofstream(dir / "record.yaml") << "black_box:\n  enabled: true\n  pre_s: 1.0\n  post_s: 1.0\n";
  const std::string file = dir / "bb.mcap";
  ChildProcess rec({bin("talus-record"), "--config", dir / "record.yaml", "--output", file, "--duration", "8"}, env);
  bus::Participant p(test_system(env), "record-test");
  auto samples = p.writer(topics::sensor_sample(msg::DEVICE_LEFT));
  auto status = p.writer(topics::safety_status());
  std::this_thread::sleep_for(1500ms);
  msg::SensorSample s;
  msg::SafetyStatus st;
  int64_t trip_at = 0;
  const int64_t t0 = monotonic_ns();
  for (uint64_t n = 1; monotonic_ns() - t0 < 5'000'000'000; ++n) {
    s.sequence_number(n);
    samples->write(s);
    if (n % 4 == 0) {
      const bool tripped = monotonic_ns() - t0 > 2'500'000'000;
      if (tripped && !trip_at) trip_at = realtime_ns();
      st.sequence_number(n / 4);
      st.state(tripped ? msg::SAFETY_STATE_TRIPPED : msg::SAFETY_STATE_ARMED);
      st.state_reason(tripped ? "test trip" : "armed");
      status->write(st);
    }
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_EQ(rec.wait(30s), 0) << rec.output();
  mcap::McapReader r(file);
  EXPECT_TRUE(mcap::validate(r).empty());
  const auto md = r.metadata();
  const auto* ev = find_metadata(md, "black_box_event");
  ASSERT_NE(ev, nullptr);
  EXPECT_NE(ev->metadata.at("reason").find("ARMED -> TRIPPED: test trip"), std::string::npos)
      << ev->metadata.at("reason");
  auto cur = r.messages({topics::sensor_sample(msg::DEVICE_LEFT).name});
  mcap::MessageView m;
  uint64_t n = 0, first = 0, last = 0, prev = 0, gaps = 0;
  while (cur.next(m)) {
    msg::SensorSample got;
    talus::wire::decode(m, got);
    if (!n) first = m.header.log_time;
    if (n && got.sequence_number() != prev + 1) ++gaps;
    prev = got.sequence_number();
    last = m.header.log_time;
    ++n;
  }
  EXPECT_EQ(gaps, 0u);
  // Window edges relative to the trip, with room for delivery delays on a loaded machine.
  EXPECT_NEAR(static_cast<double>(static_cast<int64_t>(first) - trip_at) * 1e-9, -1.0, 0.3);
  EXPECT_NEAR(static_cast<double>(static_cast<int64_t>(last) - trip_at) * 1e-9, 1.0, 0.3);
  EXPECT_GT(n, 200u);  // ~2 s of a ~190 Hz stream
}

TEST(Replay, RepublishesTheRecordedBytesExactly) {
  TempDir dir("replay");
  const auto env_a = test_env(unique_domain_id());
  auto env_b = env_a;
  env_b["TALUS_DOMAIN_ID"] = std::to_string(100 + (std::stoi(env_a.at("TALUS_DOMAIN_ID")) - 100 + 65) % 130);
  const std::string a = dir / "a.mcap", b = dir / "b.mcap";
  record_probe(env_a, a);
  ChildProcess rec({bin("talus-record"), "--output", b, "--duration", "9"}, env_b);
  // Typed readers (the generated type supports) must match the raw replay writers too.
  bus::Participant p(test_system(env_b), "replay-test");
  auto samples = p.reader(topics::sensor_sample(msg::DEVICE_RIGHT), bus::ReaderRole::Record);
  auto status = p.reader(topics::safety_status(), bus::ReaderRole::Record);
  std::this_thread::sleep_for(1000ms);
  ChildProcess rep({bin("talus-replay"), a, "--speed", "2", "--exclude", topics::heartbeat().name}, env_b);
  uint64_t typed = 0, typed_bad = 0;
  auto drain = [&] {
    msg::SensorSample s;
    while (samples->take(s)) {
      msg::SensorSample want;
      fill(want, s.sequence_number());
      ++typed;
      typed_bad += !(s == want);
    }
    msg::SafetyStatus st;
    while (status->take(st)) {
      msg::SafetyStatus want;
      fill(want, st.sequence_number());
      ++typed;
      typed_bad += !(st == want);
    }
  };
  while (rep.running()) {
    samples->wait(20ms);
    drain();
  }
  drain();
  ASSERT_EQ(rep.wait(60s), 0) << rep.output();
  ASSERT_EQ(rec.wait(60s), 0) << rec.output();
  EXPECT_GT(typed, 100u);
  EXPECT_EQ(typed_bad, 0u);

  auto payloads = [](const std::string& f) {
    std::map<std::string, std::vector<std::pair<uint64_t, std::vector<uint8_t>>>> out;
    mcap::McapReader r(f);
    auto cur = r.messages();
    mcap::MessageView m;
    while (cur.next(m)) {
      if (m.channel->topic == topics::heartbeat().name) continue;
      out[m.channel->topic].emplace_back(m.header.publish_time, std::vector<uint8_t>(m.data, m.data + m.size));
    }
    return out;
  };
  const auto pa = payloads(a), pb = payloads(b);
  EXPECT_EQ(pa.size(), 10u);
  for (const auto& [topic, msgs] : pa) {
    ASSERT_TRUE(pb.count(topic)) << topic;
    const auto& got = pb.at(topic);
    const bool best_effort =
        topic.find("sensor_sample") != std::string::npos || topic.find("actuator_command") != std::string::npos;
    if (!best_effort) {
      // Reliable topics (the replayer keeps every sample until acknowledged): all of them, exactly.
      EXPECT_EQ(got.size(), msgs.size()) << topic;
      EXPECT_TRUE(got == msgs) << topic << ": replayed bytes or publish times differ";
      continue;
    }
    // Best effort may lose samples on a loaded machine; what arrives is exact and in order.
    std::size_t j = 0;
    for (const auto& m : got) {
      while (j < msgs.size() && !(msgs[j] == m)) ++j;
      ASSERT_LT(j, msgs.size()) << topic << ": a replayed sample that is not in the recording";
      ++j;
    }
    EXPECT_GE(got.size() * 100, msgs.size() * 95) << topic << ": " << got.size() << " of " << msgs.size();
  }
}

TEST(Tools, BadFilesGiveClearErrorsNeverACrash) {
  TempDir dir("bad");
  const auto env = test_env(unique_domain_id());
  std::ofstream(dir / "junk.mcap") << "this is not an mcap file at all";
  for (const auto& tool : {"talus-export", "talus-replay"}) {
    ChildProcess p({bin(tool), dir / "junk.mcap"}, env);
    EXPECT_EQ(p.wait(30s), 1) << tool << ": " << p.output();
    EXPECT_NE(p.output().find(dir / "junk.mcap: not an MCAP file: wrong magic at file offset 0"), std::string::npos)
        << tool << ": " << p.output();
  }
  // A schema that does not define the type its name says.
  {
    std::vector<uint8_t> bytes;
    mcap::McapWriter w(std::make_unique<mcap::MemorySink>(bytes), mcap::WriterOptions{});
    const auto s = w.add_schema("talus::msg::SensorSample", "omgidl", "module talus { struct Other { uint8 x; }; };");
    const auto c = w.add_channel(s, topics::sensor_sample(msg::DEVICE_LEFT).name, "cdr");
    const uint8_t payload[] = {0, 1, 0, 0, 7};
    w.write(c, 1, 10, 10, payload, sizeof payload);
    w.close();
    std::ofstream(dir / "schema.mcap", std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    ChildProcess p({bin("talus-export"), dir / "schema.mcap", "--out", dir / "o"}, env);
    EXPECT_EQ(p.wait(30s), 1);
    EXPECT_NE(p.output().find("wrong schema for channel talus/left/sensor_sample"), std::string::npos) << p.output();
    EXPECT_NE(p.output().find("does not define 'talus::msg::SensorSample'"), std::string::npos) << p.output();
  }
  // Truncated: refused with the way out, exported with --allow-truncated.
  {
    std::vector<uint8_t> bytes;
    mcap::WriterOptions o;
    o.chunk_size = 512;
    mcap::McapWriter w(std::make_unique<mcap::MemorySink>(bytes), o);
    const auto* cs = mcap::contracts::find("talus::msg::ActuatorCommand");
    const auto s = w.add_schema(cs->type_name, "omgidl", cs->idl);
    const auto c = w.add_channel(s, topics::actuator_command(msg::DEVICE_LEFT).name, "cdr");
    for (uint64_t n = 1; n <= 100; ++n) {
      msg::ActuatorCommand m;
      fill(m, n);
      const auto p = talus::wire::serialize(m);
      w.write(c, static_cast<uint32_t>(n), n, n, p.data(), p.size());
    }
    w.close();
    // A flipped bit inside a chunk: every tool names the damaged chunk.
    auto flipped = bytes;
    {
      mcap::McapReader ok(flipped, "mem");
      const auto& ci = ok.chunk_indexes().at(1);
      flipped[ci.chunk_start_offset + ci.chunk_length - 10] ^= 0x10;
    }
    std::ofstream(dir / "crc.mcap", std::ios::binary)
        .write(reinterpret_cast<const char*>(flipped.data()), flipped.size());
    for (std::vector<std::string> cmd :
         {std::vector<std::string>{bin("talus-mcap"), "check", dir / "crc.mcap"},
          std::vector<std::string>{bin("talus-export"), dir / "crc.mcap", "--out", dir / "c0"}}) {
      ChildProcess p(cmd, env);
      EXPECT_EQ(p.wait(30s), 1) << p.output();
      EXPECT_NE(p.output().find("Chunk at file offset"), std::string::npos) << p.output();  // CRC or zstd check
    }
    bytes.resize(bytes.size() * 2 / 3);
    std::ofstream(dir / "cut.mcap", std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    ChildProcess p({bin("talus-export"), dir / "cut.mcap", "--out", dir / "c1"}, env);
    EXPECT_EQ(p.wait(30s), 1);
    EXPECT_NE(p.output().find("incomplete MCAP file"), std::string::npos) << p.output();
    ChildProcess q({bin("talus-export"), dir / "cut.mcap", "--out", dir / "c2", "--allow-truncated"}, env);
    EXPECT_EQ(q.wait(30s), 0) << q.output();
    EXPECT_GT(
        std::count(std::istreambuf_iterator<char>(std::ifstream(dir / "c2/talus__left__actuator_command.csv").rdbuf()),
                   std::istreambuf_iterator<char>(), '\n'),
        30);
  }
}
