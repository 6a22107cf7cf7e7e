// The operator-request protocol of talus/safety/requests.hpp without processes: a Supervisor fed
// with healthy inputs, an event sink that records (or fails to write) and a host that journals
// what the process would do. Orders: a permissive request is durable before it is committed and
// nothing is committed when the write fails; a restrictive one is in force before it is logged.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "safety_inputs.hpp"
#include "talus/safety/names.hpp"
#include "talus/safety/requests.hpp"

using namespace talus;
using namespace talus::safety;
using namespace talus::safety::test_inputs;

namespace {

struct Rig final : EventSink, RequestHost {
  Supervisor sup{params()};
  TransitionList auto_transitions;
  int64_t now = 1000 * kMs;
  uint64_t seq = 1;
  bool log_fails = false;
  double next_theta_rad = 0.0;                       // ankle angle of the samples take_inputs() brings
  std::vector<std::string> journal;                  // what happened, in order
  std::vector<RequestRecord> records;                // what was written (pointers valid during the call only)
  std::vector<msg::SafetyState> state_when_written;  // the committed state at each write
  std::vector<msg::SafetyState> state_recorded;      // the state each record states

  Rig() {
    sup.start({}, kReal);
    for (int i = 0; i < 20; ++i) feed(0.0);
    sup.evaluate(now, kReal, auto_transitions);
  }
  void feed(double theta) {
    sup.on_sample(msg::DEVICE_LEFT, sea_sample(seq, theta), now);
    sup.on_command(msg::DEVICE_LEFT, command(seq), now);
    sup.on_heartbeat(hb(msg::ROLE_BRIDGE, "left"), now);
    sup.on_heartbeat(hb(msg::ROLE_CONTROLLER, "left"), now);
    ++seq;
    now += kMs;
  }
  OperatorInput request(msg::OperatorCommand c) const {
    OperatorInput in;
    in.command = c;
    in.request_id = 9;
    in.publish_time_ns = kReal;
    in.operator_id = "alice";
    in.origin = "test";
    in.reason = "unit test";
    return in;
  }

  // EventSink
  bool write(const RequestRecord& r) override {
    journal.push_back(r.kind == RequestRecord::Kind::Transition ? "log transition" : "log request");
    records.push_back(r);
    state_when_written.push_back(sup.state());
    state_recorded.push_back(r.state->state);
    return !log_fails;
  }
  const char* error() const override { return "disk full"; }
  // RequestHost
  int64_t monotonic_ns() override { return now; }
  int64_t realtime_ns() override { return kReal; }
  void evaluate(bool publish) override {
    journal.push_back(publish ? "evaluate+publish" : "evaluate");
    sup.evaluate(now, kReal, auto_transitions);
  }
  void take_inputs() override {
    journal.push_back("take inputs");
    feed(next_theta_rad);
    sup.evaluate(now, kReal, auto_transitions);
  }
  void publish_status() override { journal.push_back("publish status"); }
  void announce(const Transition& t) override { journal.push_back(std::string("announce ") + state_name(t.to)); }
  void publish_event(const Transition& t) override { journal.push_back(std::string("event ") + state_name(t.to)); }
};

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "; ";
  return s;
}

}  // namespace

TEST(Requests, ArmIsDurableBeforeItIsCommitted) {
  Rig rig;
  ASSERT_EQ(rig.sup.state(), msg::SAFETY_STATE_DISARMED);
  const auto in = rig.request(msg::OPERATOR_ARM);
  const RequestResult r = handle_request(rig.sup, in, rig, rig);
  ASSERT_TRUE(r.accepted) << r.reason.data();
  EXPECT_EQ(r.resulting, msg::SAFETY_STATE_ARMED);
  EXPECT_EQ(rig.sup.state(), msg::SAFETY_STATE_ARMED);
  EXPECT_EQ(joined(rig.journal),
            "evaluate; log transition; take inputs; announce ARMED; evaluate+publish; event ARMED; ");
  ASSERT_EQ(rig.records.size(), 1u);
  EXPECT_EQ(rig.state_when_written[0], msg::SAFETY_STATE_DISARMED) << "logged before it is committed";
  EXPECT_EQ(rig.state_recorded[0], msg::SAFETY_STATE_ARMED) << "the record states the state it will have";
}

TEST(Requests, ALogThatFailsRefusesArmAndNothingIsCommitted) {
  Rig rig;
  rig.log_fails = true;
  const auto in = rig.request(msg::OPERATOR_ARM);
  const RequestResult r = handle_request(rig.sup, in, rig, rig);
  EXPECT_FALSE(r.accepted);
  EXPECT_STREQ(r.reason.data(), "ARM refused: event log write failed: disk full");
  EXPECT_EQ(rig.sup.state(), msg::SAFETY_STATE_DISARMED);
  EXPECT_EQ(r.resulting, msg::SAFETY_STATE_DISARMED);
  EXPECT_EQ(joined(rig.journal), "evaluate; log transition; evaluate+publish; ");
  EXPECT_TRUE(rig.sup.conditions().find(msg::TRIP_RECORDER_FAULT)) << "the failed write is a condition";
  // The fault holds until a write succeeds: the next ARM is refused for it (and its record is
  // that write), the one after goes through.
  rig.log_fails = false;
  rig.feed(0.0);
  const RequestResult again = handle_request(rig.sup, in, rig, rig);
  EXPECT_FALSE(again.accepted);
  EXPECT_NE(std::string(again.reason.data()).find("event log write failed"), std::string::npos) << again.reason.data();
  EXPECT_TRUE(handle_request(rig.sup, in, rig, rig).accepted);
}

TEST(Requests, ArmWithdrawnWhenTheInputsThatArrivedDuringTheWriteViolate) {
  Rig rig;
  rig.next_theta_rad = -26 * kDegToRad;  // beyond the -25 deg limit
  const auto in = rig.request(msg::OPERATOR_ARM);
  const RequestResult r = handle_request(rig.sup, in, rig, rig);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(std::string(r.reason.data()).rfind("withdrawn after logging: ", 0), 0u) << r.reason.data();
  EXPECT_EQ(rig.sup.state(), msg::SAFETY_STATE_DISARMED);
  EXPECT_EQ(joined(rig.journal), "evaluate; log transition; take inputs; log request; ");
  ASSERT_EQ(rig.records.size(), 2u);
  EXPECT_EQ(rig.state_recorded[1], msg::SAFETY_STATE_DISARMED);
}

TEST(Requests, EstopIsInForceBeforeItIsLoggedAndStaysWhenTheLogFails) {
  Rig rig;
  rig.log_fails = true;
  const auto in = rig.request(msg::OPERATOR_ESTOP);
  const RequestResult r = handle_request(rig.sup, in, rig, rig);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(rig.sup.state(), msg::SAFETY_STATE_ESTOPPED);
  EXPECT_EQ(r.resulting, msg::SAFETY_STATE_ESTOPPED);
  EXPECT_NE(std::string(r.reason.data()).find("(event log write failed: disk full)"), std::string::npos)
      << r.reason.data();
  EXPECT_EQ(joined(rig.journal),
            "evaluate; publish status; announce ESTOPPED; log transition; event ESTOPPED; evaluate+publish; ");
  EXPECT_EQ(rig.state_when_written[0], msg::SAFETY_STATE_ESTOPPED) << "committed before it is logged";
}

TEST(Requests, ARefusedRequestIsLoggedAsRefusedAndChangesNothing) {
  Rig rig;
  rig.feed(-24.5 * kDegToRad);  // inside the warning band: pre-arm fails
  const auto in = rig.request(msg::OPERATOR_ARM);
  const RequestResult r = handle_request(rig.sup, in, rig, rig);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(std::string(r.reason.data()).find("warning band"), std::string::npos) << r.reason.data();
  EXPECT_EQ(rig.sup.state(), msg::SAFETY_STATE_DISARMED);
  EXPECT_EQ(joined(rig.journal), "evaluate; log request; ");
  ASSERT_EQ(rig.records.size(), 1u);
  EXPECT_FALSE(rig.records[0].accepted);
}

TEST(Requests, ARefusalBeforeDecidingIsLoggedThenAnswered) {
  Rig rig;
  const auto in = rig.request(msg::OPERATOR_ARM);
  const RequestResult r =
      refuse_request(rig.sup, in, "ARM refused: origin 10.0.0.9 not in allowed_origins []", rig, rig);
  EXPECT_FALSE(r.accepted);
  EXPECT_STREQ(r.reason.data(), "ARM refused: origin 10.0.0.9 not in allowed_origins []");
  EXPECT_EQ(joined(rig.journal), "log request; ");
  EXPECT_EQ(rig.sup.state(), msg::SAFETY_STATE_DISARMED);
}
