// The transition table of docs/safety.md, row by row, against talus::safety::StateMachine.
// The rows are read from the document itself, so the table and the code cannot drift apart:
// an unknown event or guard fails, so does a (state, event) pair without a row.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "event_log.hpp"
#include "talus/safety/names.hpp"
#include "talus/safety/state_machine.hpp"

using namespace talus;
using namespace talus::safety;

namespace {

struct Row {
  std::string id, from, event, guard, to, latched, response;
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::vector<Row> read_table() {
  std::ifstream in(std::string(TALUS_SOURCE_DIR) + "/docs/safety.md");
  std::vector<Row> rows;
  bool in_section = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("## ", 0) == 0) in_section = line == "## Transition table";
    if (!in_section || line.rfind("| T", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    for (std::string c; std::getline(ss, c, '|');) cells.push_back(trim(c));
    if (cells.size() < 7) ADD_FAILURE() << "malformed row: " << line;
    else rows.push_back({cells[0], cells[1], cells[2], cells[3], cells[4], cells[5], cells[6]});
  }
  return rows;
}

constexpr int64_t kNow = 1'800'000'000'000'000'000;  // CLOCK_REALTIME-like
constexpr int64_t kMaxAge = 2'000'000'000;

Trip trip(msg::TripReason r, const char* detail) {
  return make_trip(r, msg::DEVICE_LEFT, 1.0, 0.5, kNow, 42, "%s", detail);
}
const Trip kPrevious = trip(msg::TRIP_ANKLE_ANGLE, "previous cause");
const Trip kPreviousEstop = trip(msg::TRIP_OPERATOR_ESTOP, "previous e-stop");

// A machine in `state`, with a typical latched cause where the state latches.
MachineState machine_in(msg::SafetyState state) {
  MachineState m;
  m.state = state;
  if (state == msg::SAFETY_STATE_TRIPPED) m.latched.add(kPrevious);
  if (state == msg::SAFETY_STATE_ESTOPPED) m.latched.add(kPreviousEstop);
  return m;
}

struct Outcome {
  MachineState m;
  bool decided = false;  // an operator request (else automatic)
  Decision d;
  Trip cause;  // the new cause, where the row has one
  LatchedList before;
};

std::string write_temp_log(const std::string& lines) {
  const std::string path = "/tmp/talus-sm-test-" + std::to_string(getpid()) + ".jsonl";
  std::ofstream(path) << lines;
  return path;
}

// Runs one row; returns false (with a failure) when the event or guard is not understood.
bool run(const Row& r, Outcome& o) {
  const auto from = parse_state(r.from);
  if (!from) {
    ADD_FAILURE() << r.id << ": unknown state " << r.from;
    return false;
  }
  o.m = machine_in(*from);
  o.before = o.m.latched;

  if (r.event == "start") {
    if (*from != msg::SAFETY_STATE_BOOT) return false;
    Restored rs;
    if (r.guard == "log empty") {
      rs.state = msg::SAFETY_STATE_DISARMED;
    } else if (r.guard == "log TRIPPED") {
      rs.state = msg::SAFETY_STATE_TRIPPED;
      rs.latched.add(kPrevious);
    } else if (r.guard == "log ESTOPPED") {
      rs.state = msg::SAFETY_STATE_ESTOPPED;
      rs.latched.add(kPreviousEstop);
    } else if (r.guard == "log ARMED without stop") {
      // Through the real event-log reader: the last record says ARMED and no stop follows.
      const std::string path =
          write_temp_log(R"({"kind":"transition","time_ns":1,"pid":1,"state":"DISARMED","latched":[]})"
                         "\n"
                         R"({"kind":"transition","time_ns":2,"pid":1,"state":"ARMED","latched":[]})"
                         "\n");
      SupervisorParams p;
      p.devices[0].present = true;
      rs = supervisor::restore_from_log(path, kNow, p).restored;
      std::filesystem::remove(path);
    } else {
      return false;
    }
    o.before = rs.latched;
    StateMachine::start(o.m, rs, kNow);
    return true;
  }

  if (r.event == "condition") {
    ConditionList active;
    if (r.guard == "limit" || r.guard == "new limit") {
      o.cause = trip(msg::TRIP_TRANSMISSION_TRAVEL, "new limit");
    } else if (r.guard == "hardware e-stop") {
      o.cause = trip(msg::TRIP_HARDWARE_ESTOP, "hardware e-stop");
    } else if (r.guard == "held before e-stop") {
      // DISARMED with a condition holding, e-stopped by the operator, the condition still there.
      const Trip held = trip(msg::TRIP_COMMAND_STALE, "held before");
      ConditionList before;
      before.add(held);
      MachineState m = machine_in(msg::SAFETY_STATE_DISARMED);
      OperatorInput in;
      in.command = msg::OPERATOR_ESTOP;
      in.operator_id = "tester";
      in.publish_time_ns = kNow;
      const Decision d = StateMachine::decide(m, in, {}, {}, kNow, kMaxAge);
      StateMachine::commit(m, d, kNow, before);
      o.m = m;
      o.before = m.latched;
      active.add(held);
      Transition t;
      while (StateMachine::on_conditions(o.m, active, t)) {
      }
      return true;
    } else {
      return false;
    }
    active.add(o.cause);
    Transition t;
    for (int i = 0; i < 4 && StateMachine::on_conditions(o.m, active, t); ++i) {
    }
    return true;
  }

  const auto cmd = parse_command(r.event);
  if (!cmd) return false;
  OperatorInput in;
  in.command = *cmd;
  in.operator_id = "tester";
  in.origin = "cli:1@test";
  in.reason = "table row";
  in.publish_time_ns = kNow;
  Permission prearm{true, ""}, clear{true, ""};
  if (r.guard == "—") {
  } else if (r.guard == "pre-arm passes" && *cmd == msg::OPERATOR_ARM) {
  } else if (r.guard == "pre-arm fails" && *cmd == msg::OPERATOR_ARM) {
    prearm = {false, "no heartbeat from controller left"};
  } else if (r.guard == "request too old") {
    in.publish_time_ns = kNow - 3 * kMaxAge;
  } else if (r.guard == "no operator id") {
    in.operator_id = "";
  } else if (r.guard == "causes cleared" && *cmd == msg::OPERATOR_RESET) {
  } else if (r.guard == "a cause persists" && *cmd == msg::OPERATOR_RESET) {
    clear = {false, "ankle angle -27.0 deg < -25.0 deg (left)"};
  } else {
    return false;
  }
  o.decided = true;
  o.d = StateMachine::decide(o.m, in, prearm, clear, kNow, kMaxAge);
  // decide() must not change anything; commit() applies.
  EXPECT_EQ(o.m.state, *from) << r.id;
  StateMachine::commit(o.m, o.d, kNow, ConditionList{});
  if (o.d.transition.happened) o.cause = o.d.transition.cause;
  return true;
}

bool same(const Trip& a, const Trip& b) {
  return a.reason == b.reason && a.device_id == b.device_id && std::string(a.detail.data()) == b.detail.data();
}

void check_latched(const Row& r, const Outcome& o) {
  const auto& l = o.m.latched;
  if (r.latched == "—") {
    EXPECT_TRUE(l.empty()) << r.id << ": expected nothing latched";
  } else if (r.latched == "unchanged" || r.latched == "restored") {
    ASSERT_EQ(l.size(), o.before.size()) << r.id;
    for (std::size_t i = 0; i < l.size(); ++i) EXPECT_TRUE(same(l[i], o.before[i])) << r.id;
  } else if (r.latched == "cause") {
    ASSERT_EQ(l.size(), 1u) << r.id;
    EXPECT_EQ(l[0].reason, o.cause.reason) << r.id;
  } else if (r.latched == "cause + previous") {
    ASSERT_EQ(l.size(), o.before.size() + 1) << r.id;
    EXPECT_EQ(l[0].reason, o.cause.reason) << r.id;
    for (std::size_t i = 0; i < o.before.size(); ++i) EXPECT_TRUE(same(l[i + 1], o.before[i])) << r.id;
  } else if (r.latched == "previous + cause") {
    ASSERT_EQ(l.size(), o.before.size() + 1) << r.id;
    for (std::size_t i = 0; i < o.before.size(); ++i) EXPECT_TRUE(same(l[i], o.before[i])) << r.id;
    EXPECT_EQ(l[l.size() - 1].reason, o.cause.reason) << r.id;
  } else if (r.latched == "SUPERVISOR_LOST") {
    ASSERT_EQ(l.size(), 1u) << r.id;
    EXPECT_EQ(l[0].reason, msg::TRIP_SUPERVISOR_LOST) << r.id;
  } else {
    ADD_FAILURE() << r.id << ": unknown 'latched after' value " << r.latched;
  }
}

void check_response(const Row& r, const Outcome& o) {
  if (r.response == "—") {
    EXPECT_FALSE(o.decided) << r.id << ": an automatic row has no response";
    return;
  }
  ASSERT_TRUE(o.decided) << r.id;
  if (r.response == "accepted") {
    EXPECT_TRUE(o.d.accepted) << r.id << ": " << o.d.reason.data();
    EXPECT_TRUE(o.d.transition.happened) << r.id;
  } else if (r.response == "accepted (no-op)") {
    EXPECT_TRUE(o.d.accepted) << r.id << ": " << o.d.reason.data();
    EXPECT_FALSE(o.d.transition.happened) << r.id;
  } else if (r.response == "refused") {
    EXPECT_FALSE(o.d.accepted) << r.id;
    EXPECT_FALSE(o.d.transition.happened) << r.id;
    EXPECT_NE(o.d.reason[0], '\0') << r.id << ": a refusal says why";
  } else {
    ADD_FAILURE() << r.id << ": unknown response " << r.response;
  }
  EXPECT_EQ(o.d.resulting, o.m.state) << r.id << ": resulting_state must be the state after the request";
}

}  // namespace

TEST(TransitionTable, HasRowsForEveryStateAndEvent) {
  const auto rows = read_table();
  ASSERT_GE(rows.size(), 40u) << "docs/safety.md: transition table not found or truncated";
  std::set<std::pair<std::string, std::string>> have;
  std::set<std::string> ids;
  for (const auto& r : rows) {
    have.insert({r.from, r.event});
    EXPECT_TRUE(ids.insert(r.id).second) << "duplicate row id " << r.id;
  }
  for (const char* s : {"BOOT", "DISARMED", "ARMED", "TRIPPED", "ESTOPPED"}) {
    for (const char* e : {"ARM", "DISARM", "RESET", "ESTOP", "SELECT_LAW", "condition"}) {
      EXPECT_TRUE(have.count({s, e})) << "no row for " << s << " x " << e;
    }
  }
  EXPECT_TRUE(have.count({"BOOT", "start"}));
}

TEST(TransitionTable, EveryRowHolds) {
  for (const auto& r : read_table()) {
    SCOPED_TRACE(r.id + ": " + r.from + " --" + r.event + " [" + r.guard + "]--> " + r.to);
    Outcome o;
    if (!run(r, o)) {
      ADD_FAILURE() << r.id << ": event '" << r.event << "' with guard '" << r.guard
                    << "' is not understood by the test";
      continue;
    }
    EXPECT_STREQ(state_name(o.m.state), r.to.c_str()) << r.id;
    check_latched(r, o);
    check_response(r, o);
  }
}

// Details the table cannot show.

TEST(StateMachine, DecideDoesNotChangeTheMachineAndCommitApplies) {
  MachineState m = machine_in(msg::SAFETY_STATE_DISARMED);
  OperatorInput in;
  in.command = msg::OPERATOR_ARM;
  in.operator_id = "alice";
  in.reason = "trial 3";
  in.publish_time_ns = kNow;
  const Decision d = StateMachine::decide(m, in, {true, ""}, {true, ""}, kNow, kMaxAge);
  EXPECT_EQ(m.state, msg::SAFETY_STATE_DISARMED);
  EXPECT_TRUE(d.permissive) << "arming must be logged before it takes effect";
  StateMachine::commit(m, d, kNow, {});
  EXPECT_EQ(m.state, msg::SAFETY_STATE_ARMED);
  EXPECT_STREQ(m.armed_by.data(), "alice");
  EXPECT_STREQ(d.transition.reason.data(), "armed by alice: trial 3");
}

TEST(StateMachine, RestrictiveTransitionsAreNotPermissive) {
  for (auto from : {msg::SAFETY_STATE_ARMED, msg::SAFETY_STATE_DISARMED}) {
    MachineState m = machine_in(from);
    OperatorInput in;
    in.command = msg::OPERATOR_ESTOP;
    in.operator_id = "bob";
    in.publish_time_ns = kNow;
    EXPECT_FALSE(StateMachine::decide(m, in, {}, {}, kNow, kMaxAge).permissive);
  }
  MachineState m = machine_in(msg::SAFETY_STATE_TRIPPED);
  OperatorInput in;
  in.command = msg::OPERATOR_RESET;
  in.operator_id = "bob";
  in.publish_time_ns = kNow;
  EXPECT_TRUE(StateMachine::decide(m, in, {}, {true, ""}, kNow, kMaxAge).permissive)
      << "a reset leaves a latched state";
}

TEST(StateMachine, RefusalsSayWhy) {
  MachineState m = machine_in(msg::SAFETY_STATE_DISARMED);
  OperatorInput in;
  in.command = msg::OPERATOR_ARM;
  in.operator_id = "alice";
  in.publish_time_ns = kNow;
  auto d = StateMachine::decide(m, in, {false, "no heartbeat from controller left"}, {}, kNow, kMaxAge);
  EXPECT_STREQ(d.reason.data(), "arm refused: pre-arm: no heartbeat from controller left");
  m = machine_in(msg::SAFETY_STATE_TRIPPED);
  in.command = msg::OPERATOR_RESET;
  d = StateMachine::decide(m, in, {}, {false, "ankle angle -27.0 deg < -25.0 deg (left)"}, kNow, kMaxAge);
  EXPECT_STREQ(d.reason.data(), "reset refused: ankle angle -27.0 deg < -25.0 deg (left)");
  in.command = msg::OPERATOR_ARM;
  d = StateMachine::decide(m, in, {true, ""}, {}, kNow, kMaxAge);
  EXPECT_NE(std::string(d.reason.data()).find("reset first"), std::string::npos) << d.reason.data();
}

TEST(StateMachine, TripRecordsTheConditionThatCausedIt) {
  MachineState m = machine_in(msg::SAFETY_STATE_ARMED);
  ConditionList active;
  active.add(make_trip(msg::TRIP_COMMANDED_CURRENT, msg::DEVICE_RIGHT, 8.0, 5.0, kNow, 1234, "commanded current"));
  active.add(make_trip(msg::TRIP_COMMAND_STALE, msg::DEVICE_RIGHT, 0.03, 0.02, kNow, 1234, "stale"));
  Transition t;
  ASSERT_TRUE(StateMachine::on_conditions(m, active, t));
  EXPECT_EQ(t.to, msg::SAFETY_STATE_TRIPPED);
  EXPECT_EQ(t.cause.reason, msg::TRIP_COMMANDED_CURRENT) << "the first (highest-ranked) condition is the cause";
  EXPECT_EQ(t.cause.device_id, msg::DEVICE_RIGHT);
  EXPECT_EQ(t.cause.value, 8.0);
  EXPECT_EQ(t.cause.limit, 5.0);
  EXPECT_EQ(t.cause.time_ns, kNow);
  EXPECT_EQ(t.cause.sample_sequence_number, 1234u);
  // The simultaneous second condition is latched too, on the next call, then nothing more.
  ASSERT_TRUE(StateMachine::on_conditions(m, active, t));
  EXPECT_TRUE(t.latched_only);
  EXPECT_FALSE(StateMachine::on_conditions(m, active, t));
  ASSERT_EQ(m.latched.size(), 2u);
  EXPECT_EQ(m.latched[1].reason, msg::TRIP_COMMAND_STALE);
}

TEST(StateMachine, ConditionThatClearedBeforeTheEstopIsLatchedWhenItReturns) {
  const Trip held = trip(msg::TRIP_COMMAND_STALE, "held before");
  ConditionList with;
  with.add(held);
  MachineState m = machine_in(msg::SAFETY_STATE_DISARMED);
  OperatorInput in;
  in.command = msg::OPERATOR_ESTOP;
  in.operator_id = "tester";
  in.publish_time_ns = kNow;
  StateMachine::commit(m, StateMachine::decide(m, in, {}, {}, kNow, kMaxAge), kNow, with);
  Transition t;
  EXPECT_FALSE(StateMachine::on_conditions(m, with, t)) << "held before the e-stop: not a cause";
  EXPECT_FALSE(StateMachine::on_conditions(m, ConditionList{}, t)) << "cleared";
  EXPECT_TRUE(StateMachine::on_conditions(m, with, t)) << "back after clearing: a new cause";
  EXPECT_TRUE(m.latched.contains(msg::TRIP_COMMAND_STALE, msg::DEVICE_LEFT));
}
