// A SELECT_LAW request changes talus-controller's law only once the real talus-supervisor has
// accepted it (logged, origin and state checked). The test plays the bridge (samples) and the
// operator (requests); the controller and the supervisor are the real processes, over real DDS.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "child_process.hpp"
#include "talus/bus.hpp"
#include "talus/clock.hpp"

using namespace std::chrono_literals;
using namespace talus;
using namespace talus::testing;
namespace fs = std::filesystem;

TEST(LawSelection, TheControllerChangesItsLawOnlyWhenTheSupervisorAccepts) {
  const int domain = unique_domain_id();
  auto env = test_env(domain);
  for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
  const std::string cfg = std::string(TALUS_SOURCE_DIR) + "/config";
  const std::string event_log = "/tmp/talus-law-selection-" + std::to_string(getpid()) + ".jsonl";
  fs::remove(event_log);
  const SystemConfig sys = load_system_config(cfg + "/talus.yaml");
  bus::Participant participant(sys, "law-selection-test");
  auto samples = participant.writer(topics::sensor_sample(msg::DEVICE_LEFT));
  auto requests = participant.writer(topics::operator_request());
  auto responses = participant.reader(topics::operator_response(), bus::ReaderRole::Record);
  auto states = participant.reader(topics::controller_state(msg::DEVICE_LEFT), bus::ReaderRole::Record);
  ChildProcess controller({bin("talus-controller"), "--config-dir", cfg}, env);  // shipped: adaptive
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while ((samples->status().matched == 0 || requests->status().matched == 0 || states->status().matched == 0) &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_GT(requests->status().matched, 0) << controller.output();

  msg::SensorSample s;
  s.device_id(msg::DEVICE_LEFT);
  s.device_kind(msg::DEVICE_KIND_SERIES_ELASTIC);
  uint64_t seq = 0;
  // The law the controller runs now: the ControllerState answering a fresh sample says.
  auto law_now = [&]() -> int {
    msg::ControllerState st;
    for (int i = 0; i < 40; ++i) {
      ++seq;
      s.sequence_number(seq);
      s.hw_time_ns(static_cast<int64_t>(seq) * 1'000'000);
      samples->write(s);
      if (states->wait(50ms)) {
        int law = -1;
        while (states->take(st)) {
          if (st.sample_sequence_number() == seq) law = st.law();
        }
        if (law >= 0) return law;
      }
    }
    return -1;
  };
  auto request = [&](uint64_t id) {
    msg::OperatorRequest r;
    r.request_id(id);
    r.publish_time_ns(realtime_ns());
    r.command(msg::OPERATOR_SELECT_LAW);
    r.law(msg::LAW_PID);
    r.device_id(msg::DEVICE_LEFT);
    r.operator_id("law-test");
    r.origin("law-selection-test");
    r.reason("issue: SELECT_LAW without the supervisor");
    requests->write(r);
  };
  ASSERT_EQ(law_now(), msg::LAW_ADAPTIVE_BACKSTEPPING) << controller.output();

  // 1. No supervisor: nobody accepted the request, so nothing changes.
  request(1);
  std::this_thread::sleep_for(1s);
  EXPECT_EQ(law_now(), msg::LAW_ADAPTIVE_BACKSTEPPING) << "the request alone changed the law\n" << controller.output();

  // 2. The supervisor (DISARMED: it has no objection) accepts a new request: now it changes.
  ChildProcess supervisor({bin("talus-supervisor"), "--config-dir", cfg, "--event-log", event_log}, env);
  const auto sup_deadline = std::chrono::steady_clock::now() + 30s;
  while (responses->status().matched == 0 && std::chrono::steady_clock::now() < sup_deadline)
    std::this_thread::sleep_for(10ms);
  ASSERT_GT(responses->status().matched, 0) << supervisor.output();
  std::this_thread::sleep_for(500ms);  // the supervisor's side of the match with this test's writer
  bool accepted = false;
  msg::OperatorResponse a;
  for (uint64_t id = 2; id < 12 && !accepted; ++id) {  // a request sent before the match is lost: again
    request(id);
    const auto answer_deadline = std::chrono::steady_clock::now() + 2s;
    while (!accepted && std::chrono::steady_clock::now() < answer_deadline) {
      if (responses->wait(100ms)) {
        while (responses->take(a)) {
          if (a.request_id() == id && a.origin() == "law-selection-test") {
            ASSERT_TRUE(a.accepted()) << a.reason() << "\n" << supervisor.output();
            accepted = true;
          }
        }
      }
    }
  }
  ASSERT_TRUE(accepted) << "no answer from the supervisor\n" << supervisor.output();
  int law = -1;
  for (int i = 0; i < 50 && law != msg::LAW_PID; ++i) law = law_now();
  EXPECT_EQ(law, msg::LAW_PID) << "accepted, yet the law did not change\n" << controller.output();
  EXPECT_EQ(controller.stop(), 0) << controller.output();
  EXPECT_EQ(supervisor.stop(), 0) << supervisor.output();
  fs::remove(event_log);
}
