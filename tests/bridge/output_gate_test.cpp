// The bridge's own safety layer, decision by decision.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "talus/bridge/output_gate.hpp"

using namespace talus;
using namespace talus::bridge;

namespace {
constexpr int64_t kMs = 1'000'000;

GateParams params() {
  GateParams p;
  p.command_watchdog_ns = 5 * kMs;
  p.max_command_age_samples = 3;
  p.supervisor_timeout_ns = 50 * kMs;
  p.hardware_current_limit_a = 5.0;
  p.reject_above_a = 15.0;
  return p;
}

CommandInput cmd(double amps, uint64_t answers, int64_t at, msg::ControlMode mode = msg::MODE_TRACKING) {
  CommandInput c;
  c.present = true;
  c.device_id = msg::DEVICE_LEFT;
  c.sequence_number = answers + 1000;
  c.answers_sample = answers;
  c.current_a = amps;
  c.mode = mode;
  c.received_ns = at;
  return c;
}

StatusInput armed(int64_t at) { return {true, msg::SAFETY_STATE_ARMED, at}; }

}  // namespace

TEST(OutputGate, ZeroWithoutSupervisorEvenWithCommands) {
  OutputGate g(msg::DEVICE_LEFT, params());
  g.on_command(cmd(1.0, 10, 100 * kMs));
  const auto d = g.decide(100 * kMs, 10, false);
  EXPECT_EQ(d.current_a, 0.0);
  EXPECT_EQ(d.gate, msg::GATE_SUPERVISOR_STALE);
}

TEST(OutputGate, AppliesFreshCommandWhenArmed) {
  OutputGate g(msg::DEVICE_LEFT, params());
  g.on_status(armed(100 * kMs));
  g.on_command(cmd(1.25, 10, 100 * kMs));
  const auto d = g.decide(101 * kMs, 11, false);
  EXPECT_EQ(d.gate, msg::GATE_OPEN);
  EXPECT_DOUBLE_EQ(d.current_a, 1.25);
  EXPECT_EQ(d.command_sequence_number, 1010u);
  EXPECT_EQ(g.counters().commands_applied(), 1u);
}

TEST(OutputGate, EveryNonArmedStateIsZero) {
  for (auto st :
       {msg::SAFETY_STATE_BOOT, msg::SAFETY_STATE_DISARMED, msg::SAFETY_STATE_TRIPPED, msg::SAFETY_STATE_ESTOPPED}) {
    OutputGate g(msg::DEVICE_LEFT, params());
    g.on_status({true, st, 100 * kMs});
    g.on_command(cmd(1.0, 10, 100 * kMs));
    const auto d = g.decide(100 * kMs, 10, false);
    EXPECT_EQ(d.current_a, 0.0) << st;
    EXPECT_EQ(d.gate, msg::GATE_NOT_ARMED) << st;
  }
}

TEST(OutputGate, DeadManWhenSupervisorStatusAges) {
  OutputGate g(msg::DEVICE_LEFT, params());
  g.on_status(armed(0));
  g.on_command(cmd(1.0, 10, 50 * kMs));
  EXPECT_EQ(g.decide(50 * kMs, 10, false).gate, msg::GATE_OPEN);
  g.on_command(cmd(1.0, 11, 51 * kMs));
  const auto d = g.decide(51 * kMs, 11, false);  // status now 51 ms old > 50 ms
  EXPECT_EQ(d.gate, msg::GATE_SUPERVISOR_STALE);
  EXPECT_EQ(d.current_a, 0.0);
}

TEST(OutputGate, WatchdogZeroesWhenCommandsStop) {
  OutputGate g(msg::DEVICE_LEFT, params());
  g.on_status(armed(100 * kMs));
  g.on_command(cmd(2.0, 10, 100 * kMs));
  EXPECT_EQ(g.decide(105 * kMs, 10, false).gate, msg::GATE_OPEN);  // exactly at the watchdog: still ok
  const auto d = g.decide(105 * kMs + 1, 10, false);
  EXPECT_EQ(d.gate, msg::GATE_COMMAND_STALE);
  EXPECT_EQ(d.current_a, 0.0);
  EXPECT_EQ(g.counters().watchdog_zeroed_ticks(), 1u);
}

TEST(OutputGate, CommandAnsweringOldSampleIsStale) {
  OutputGate g(msg::DEVICE_LEFT, params());
  g.on_status(armed(100 * kMs));
  g.on_command(cmd(2.0, 10, 100 * kMs));
  EXPECT_EQ(g.decide(100 * kMs, 12, false).gate, msg::GATE_OPEN);           // 2 samples old
  EXPECT_EQ(g.decide(100 * kMs, 13, false).gate, msg::GATE_COMMAND_STALE);  // 3 samples old
  EXPECT_EQ(g.decide(100 * kMs, 9, false).gate, msg::GATE_COMMAND_STALE);   // from the future
}

TEST(OutputGate, NonFiniteAndImplausibleRejectedAndCounted) {
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity(), -16.0, 15.01}) {
    OutputGate g(msg::DEVICE_LEFT, params());
    g.on_status(armed(100 * kMs));
    g.on_command(cmd(1.0, 10, 100 * kMs));
    g.on_command(cmd(bad, 11, 101 * kMs));
    const auto d = g.decide(101 * kMs, 11, false);
    EXPECT_EQ(d.gate, msg::GATE_COMMAND_REJECTED) << bad;
    EXPECT_EQ(d.current_a, 0.0) << "a rejected command must not fall back to the previous one";
    EXPECT_EQ(g.counters().commands_rejected(), 1u);
    g.on_command(cmd(0.5, 12, 102 * kMs));  // a good command reopens
    EXPECT_EQ(g.decide(102 * kMs, 12, false).gate, msg::GATE_OPEN);
  }
}

TEST(OutputGate, CommandForOtherDeviceRejected) {
  OutputGate g(msg::DEVICE_LEFT, params());
  g.on_status(armed(100 * kMs));
  auto c = cmd(1.0, 10, 100 * kMs);
  c.device_id = msg::DEVICE_RIGHT;
  g.on_command(c);
  EXPECT_EQ(g.decide(100 * kMs, 10, false).gate, msg::GATE_COMMAND_REJECTED);
}

TEST(OutputGate, ClampsToHardwareLimitVisibly) {
  OutputGate g(msg::DEVICE_LEFT, params());
  g.on_status(armed(100 * kMs));
  g.on_command(cmd(-7.5, 10, 100 * kMs));
  const auto d = g.decide(100 * kMs, 10, false);
  EXPECT_EQ(d.gate, msg::GATE_OPEN);
  EXPECT_DOUBLE_EQ(d.current_a, -5.0);
  EXPECT_TRUE(d.clamped);
  EXPECT_EQ(g.counters().commands_clamped(), 1u);
}

TEST(OutputGate, HardwareEstopWinsOverEverything) {
  OutputGate g(msg::DEVICE_LEFT, params());
  g.on_status(armed(100 * kMs));
  g.on_command(cmd(1.0, 10, 100 * kMs));
  const auto d = g.decide(100 * kMs, 10, true);
  EXPECT_EQ(d.gate, msg::GATE_HARDWARE_ESTOP);
  EXPECT_EQ(d.current_a, 0.0);
}

TEST(OutputGate, ControllerZeroModes) {
  for (auto mode : {msg::MODE_ZERO_OUTPUT, msg::MODE_FAULT}) {
    OutputGate g(msg::DEVICE_LEFT, params());
    g.on_status(armed(100 * kMs));
    g.on_command(cmd(3.0, 10, 100 * kMs, mode));
    const auto d = g.decide(100 * kMs, 10, false);
    EXPECT_EQ(d.gate, msg::GATE_CONTROLLER_ZERO);
    EXPECT_EQ(d.current_a, 0.0);
  }
}

TEST(OutputGate, TestSwitchStandsInForSupervisorOnly) {
  auto p = params();
  p.assume_armed_for_tests = true;
  OutputGate g(msg::DEVICE_LEFT, p);
  g.on_command(cmd(1.0, 10, 100 * kMs));
  EXPECT_EQ(g.decide(100 * kMs, 10, false).gate, msg::GATE_OPEN);
  EXPECT_EQ(g.decide(100 * kMs, 10, true).gate, msg::GATE_HARDWARE_ESTOP);  // e-stop still wins
  EXPECT_EQ(g.decide(200 * kMs, 10, false).gate, msg::GATE_COMMAND_STALE);  // watchdog still works
}

TEST(OutputGate, DefaultParamsNeverAssumeArmed) { EXPECT_FALSE(GateParams{}.assume_armed_for_tests); }

TEST(OutputGate, InvalidParamsRejected) {
  auto p = params();
  p.reject_above_a = 1.0;
  EXPECT_THROW(OutputGate(msg::DEVICE_LEFT, p), std::invalid_argument);
}

// ---------------------------------------------------------------- who may speak (defence in depth)
// Without DDS Security any peer can publish SafetyStatus = ARMED and commands. The gate believes
// only the sole matched supervisor and controller; a second writer on either topic zeroes.

TEST(OutputGate, StatusFromAnotherThanTheSoleSupervisorIsIgnoredAndCounted) {
  OutputGate g(msg::DEVICE_LEFT, params());
  g.on_writers(1, 1);
  StatusInput forged = armed(100 * kMs);
  forged.source = SampleSource::Foreign;
  g.on_status(forged);
  g.on_command(cmd(1.2345, 10, 100 * kMs));
  auto d = g.decide(101 * kMs, 10, false);
  EXPECT_EQ(d.current_a, 0.0);
  EXPECT_EQ(d.gate, msg::GATE_SUPERVISOR_STALE) << "a forged ARMED is not a status at all";
  EXPECT_EQ(g.counters().status_foreign(), 1u);
  // The sole supervisor's own ARMED opens the gate.
  g.on_status(armed(101 * kMs));
  d = g.decide(102 * kMs, 10, false);
  EXPECT_EQ(d.gate, msg::GATE_OPEN);
}

TEST(OutputGate, ASecondStatusWriterZeroesUntilOneIsLeft) {
  OutputGate g(msg::DEVICE_LEFT, params());
  g.on_writers(1, 1);
  g.on_status(armed(100 * kMs));
  g.on_command(cmd(1.0, 10, 100 * kMs));
  ASSERT_EQ(g.decide(101 * kMs, 10, false).gate, msg::GATE_OPEN);
  g.on_writers(2, 1);
  StatusInput during = armed(102 * kMs);
  during.source = SampleSource::Conflict;
  g.on_status(during);
  g.on_command(cmd(1.0, 11, 102 * kMs));
  auto d = g.decide(102 * kMs, 11, false);
  EXPECT_EQ(d.current_a, 0.0);
  EXPECT_EQ(d.gate, msg::GATE_SUPERVISOR_CONFLICT);
  EXPECT_EQ(g.counters().conflict_zeroed_ticks(), 1u);
  EXPECT_EQ(g.counters().status_foreign(), 1u);
  // The second writer leaves: the status from before the conflict has gone stale meanwhile,
  // so nothing opens until the sole supervisor speaks again.
  g.on_writers(1, 1);
  g.on_command(cmd(1.0, 12, 200 * kMs));
  EXPECT_EQ(g.decide(200 * kMs, 12, false).gate, msg::GATE_SUPERVISOR_STALE);
  g.on_status(armed(200 * kMs));
  EXPECT_EQ(g.decide(200 * kMs, 12, false).gate, msg::GATE_OPEN);
}

TEST(OutputGate, ASecondCommandWriterZeroesAndForeignCommandsNeverApply) {
  OutputGate g(msg::DEVICE_LEFT, params());
  g.on_writers(1, 2);
  g.on_status(armed(100 * kMs));
  CommandInput rogue = cmd(1.2345, 10, 100 * kMs);
  rogue.source = SampleSource::Conflict;
  g.on_command(rogue);
  auto d = g.decide(100 * kMs, 10, false);
  EXPECT_EQ(d.current_a, 0.0);
  EXPECT_EQ(d.gate, msg::GATE_COMMAND_CONFLICT);
  g.on_writers(1, 1);
  rogue.source = SampleSource::Foreign;
  g.on_command(rogue);
  d = g.decide(100 * kMs, 10, false);
  EXPECT_EQ(d.gate, msg::GATE_NO_COMMAND) << "no command from the sole controller yet";
  EXPECT_EQ(g.counters().commands_foreign(), 2u);
  EXPECT_EQ(g.counters().commands_applied(), 0u);
}

TEST(SampleSource, SoleForeignConflict) {
  WriterId a, b;
  a.bytes[15] = 1;
  b.bytes[15] = 2;
  MatchedWriters m;
  EXPECT_EQ(classify_source(a, m), SampleSource::Foreign) << "no writer matched yet";
  m.add(a);
  EXPECT_EQ(classify_source(a, m), SampleSource::Sole);
  EXPECT_EQ(classify_source(b, m), SampleSource::Foreign);
  m.add(b);
  EXPECT_EQ(classify_source(a, m), SampleSource::Conflict);
  m.remove(a);
  EXPECT_EQ(classify_source(b, m), SampleSource::Sole);
  EXPECT_EQ(classify_source(a, m), SampleSource::Foreign);
}

TEST(SampleSource, MatchedWritersCountPastCapacityAndOwnParticipant) {
  MatchedWriters m;
  WriterId own;
  own.bytes[0] = 7;
  own.bytes[15] = 3;
  WriterId own_other_entity = own;
  own_other_entity.bytes[15] = 4;
  m.add(own);
  for (int i = 0; i < MatchedWriters::kCapacity + 2; ++i) {
    WriterId w;
    w.bytes[0] = static_cast<uint8_t>(100 + i);
    m.add(w);
  }
  EXPECT_EQ(m.count, MatchedWriters::kCapacity + 3);
  EXPECT_EQ(m.others_than(own_other_entity), MatchedWriters::kCapacity + 2);
  m.remove(own);
  EXPECT_EQ(m.count, MatchedWriters::kCapacity + 2);
  EXPECT_EQ(m.others_than(own), MatchedWriters::kCapacity + 2);
}
