// The launcher's trial session (services/launch/session.hpp) and the shared loop counts
// (talus/loop_counts.hpp), driven with contract messages.
#include <gtest/gtest.h>

#include <cmath>

#include "session.hpp"
#include "talus/loop_counts.hpp"

using namespace talus;
using namespace talus::launch;

namespace {

msg::BridgeCounters counters(uint32_t overruns, uint32_t late) {
  msg::BridgeCounters c;
  c.overruns(overruns);
  c.answers_late(late);
  return c;
}

msg::SafetyStatus status(msg::SafetyState s, msg::TripReason r = msg::TRIP_NONE, const char* detail = "") {
  msg::SafetyStatus st;
  st.state(s);
  if (r != msg::TRIP_NONE) {
    msg::Trip t;
    t.reason(r);
    t.detail(detail);
    st.latched_trips().push_back(t);
  }
  st.state_reason(detail);
  return st;
}

}  // namespace

TEST(LoopCounts, RateMissingAndLateFromTheBridgesOwnNumbers) {
  LoopCounts l;
  const int64_t ms = 1'000'000;
  // 1001 samples over exactly 1 s of the bridge's stamps, 5 never seen, counters moving.
  for (uint64_t s = 100; s <= 1100; ++s) {
    if (s >= 500 && s < 505) continue;
    l.on_sample(s, static_cast<int64_t>(s - 100) * ms,
                counters(static_cast<uint32_t>(2 + (s - 100) / 100), static_cast<uint32_t>((s - 100) / 50)));
  }
  EXPECT_EQ(l.ticks(), 1001u);
  EXPECT_EQ(l.missing(), 5u);
  EXPECT_NEAR(l.ticks_per_s(), 1000.0, 1e-9);
  EXPECT_EQ(l.missed_deadlines(), 10u) << "counted from the first sample seen, not since the bridge started";
  EXPECT_EQ(l.answers_late(), 20u);
  EXPECT_NEAR(l.fraction(l.answers_late()), 20.0 / 1001.0, 1e-12);
}

TEST(LoopCounts, ARestartedBridgeContinuesTheTotals) {
  LoopCounts l;
  const int64_t ms = 1'000'000;
  for (uint64_t s = 1; s <= 501; ++s) l.on_sample(s, static_cast<int64_t>(s) * ms, counters(3, 0));
  // Restart: sequence starts over, counters too; 2 s later.
  for (uint64_t s = 1; s <= 501; ++s)
    l.on_sample(s, 2'000 * ms + static_cast<int64_t>(s) * ms, counters(static_cast<uint32_t>(s / 100), 0));
  EXPECT_EQ(l.ticks(), 1002u);
  EXPECT_EQ(l.missing(), 0u);
  EXPECT_NEAR(l.ticks_per_s(), 1000.0, 1e-9) << "the restart gap is not a slow loop";
  EXPECT_EQ(l.missed_deadlines(), 5u);
}

TEST(TrialSession, AnEstopResetAndRearmIsListedButNotAFailure) {
  TrialSession s;
  s.on_status(status(msg::SAFETY_STATE_DISARMED), 0.0);
  s.on_status(status(msg::SAFETY_STATE_ARMED), 1.0);
  s.on_status(status(msg::SAFETY_STATE_ESTOPPED, msg::TRIP_OPERATOR_ESTOP, "estop from tester"), 5.0);
  s.on_status(status(msg::SAFETY_STATE_ESTOPPED, msg::TRIP_OPERATOR_ESTOP, "estop from tester"), 5.1);
  ASSERT_EQ(s.take_new().size(), 1u);
  EXPECT_TRUE(s.take_new().empty()) << "announced once";
  s.on_status(status(msg::SAFETY_STATE_DISARMED), 7.0);
  s.on_status(status(msg::SAFETY_STATE_ARMED), 8.0);
  ASSERT_EQ(s.interruptions().size(), 1u);
  const auto& i = s.interruptions()[0];
  EXPECT_EQ(i.reason, msg::TRIP_OPERATOR_ESTOP);
  EXPECT_DOUBLE_EQ(i.at_s, 5.0);
  EXPECT_DOUBLE_EQ(i.reset_at_s, 7.0);
  EXPECT_DOUBLE_EQ(i.rearmed_at_s, 8.0);
  EXPECT_FALSE(i.is_failure());

  HealthInputs in;
  in.session = &s;
  EXPECT_TRUE(judge(in).healthy);
  s.on_status(status(msg::SAFETY_STATE_TRIPPED, msg::TRIP_ANKLE_ANGLE, "ankle angle 17 deg > 15 deg"), 9.0);
  const Verdict v = judge(in);
  EXPECT_FALSE(v.healthy) << "a limit trip is a failure, even after a reset";
  ASSERT_EQ(v.problems.size(), 1u);
  EXPECT_NE(v.problems[0].find("ANKLE_ANGLE"), std::string::npos) << v.problems[0];
}

TEST(TrialSession, ATripLatchedBeforeTheSessionIsNotThisTrialsFailure) {
  TrialSession s;
  s.on_status(status(msg::SAFETY_STATE_TRIPPED, msg::TRIP_SAMPLE_STALE, "newest sample 120 ms old"), 0.0);
  ASSERT_EQ(s.interruptions().size(), 1u);
  EXPECT_TRUE(s.interruptions()[0].from_earlier_run);
  EXPECT_TRUE(s.latched());
  s.on_status(status(msg::SAFETY_STATE_DISARMED), 3.0);
  EXPECT_DOUBLE_EQ(s.interruptions()[0].reset_at_s, 3.0);
  HealthInputs in;
  in.session = &s;
  EXPECT_TRUE(judge(in).healthy);
}

TEST(TrialSession, TheTickRateMustBeWithinHalfAPercent) {
  TrialSession s;
  LoopCounts slow, ok;
  const int64_t ms = 1'000'000;
  for (uint64_t k = 0; k <= 973; ++k) slow.on_sample(k + 1, static_cast<int64_t>(k) * 1000 * ms / 973, counters(0, 0));
  for (uint64_t k = 0; k <= 996; ++k) ok.on_sample(k + 1, static_cast<int64_t>(k) * 1000 * ms / 996, counters(0, 0));
  HealthInputs in;
  in.session = &s;
  in.configured_rate_hz = 1000.0;
  in.loops = {&ok};
  EXPECT_TRUE(judge(in).healthy) << "996 /s is within 0.5 %";
  in.loops = {&slow};
  const Verdict v = judge(in);
  EXPECT_FALSE(v.healthy) << "973 /s (issue 12's quiet host) is not";
  EXPECT_NE(v.problems.at(0).find("973.0"), std::string::npos) << v.problems[0];
}

TEST(TrialSession, TheRecordingMustHoldTheSamplesTheLauncherSaw) {
  TrialSession s;
  HealthInputs in;
  in.session = &s;
  RecordingCoverage c{"demo.mcap", "left", 6000, true, 6120};  // recorded until the bridge stopped
  in.recorded = {c};
  EXPECT_TRUE(judge(in).healthy) << "more than the launcher saw";
  in.recorded[0].recorded_ticks = 5980;
  EXPECT_TRUE(judge(in).healthy) << "20 fewer: within 0.5 %";
  in.recorded[0].recorded_ticks = 4000;
  Verdict v = judge(in);
  ASSERT_FALSE(v.healthy) << "the recorder joined two seconds late";
  EXPECT_EQ(v.problems.at(0),
            "demo.mcap holds 4000 samples of left, the launcher saw 6000: part of the trial is "
            "not recorded");
  in.recorded[0].recorded_ticks = 0;
  v = judge(in);
  ASSERT_FALSE(v.healthy);
  EXPECT_EQ(v.problems.at(0),
            "demo.mcap holds no samples of left (the launcher saw 6000): the recorder never "
            "received them");
  in.recorded[0].closed = false;
  v = judge(in);
  ASSERT_FALSE(v.healthy);
  EXPECT_NE(v.problems.at(0).find("no trial_end"), std::string::npos) << v.problems[0];
}

TEST(TrackingStats, ErrorInTheDevicesOwnUnitsOnlyWhileArmedAndTracking) {
  TrackingStats t;
  msg::ControllerState cs;
  cs.mode(msg::MODE_TRACKING);
  cs.tracked(msg::TRACKED_HEEL_POSITION_M);
  cs.error(0.002);
  t.on_state(cs, false);
  EXPECT_EQ(t.tracking_samples(), 0u) << "disarmed: not counted";
  t.on_state(cs, true);
  cs.error(-0.002);
  t.on_state(cs, true);
  cs.tracked(msg::TRACKED_ANKLE_ANGLE_RAD);
  cs.error(0.01);
  t.on_state(cs, true);
  const auto& heel = t.quantities()[msg::TRACKED_HEEL_POSITION_M];
  EXPECT_NEAR(heel.rms(), 2.0, 1e-9) << heel.unit;
  EXPECT_STREQ(heel.unit, "mm");
  const auto& ankle = t.quantities()[msg::TRACKED_ANKLE_ANGLE_RAD];
  EXPECT_NEAR(ankle.rms(), 0.01 * 180 / M_PI, 1e-9);
  EXPECT_STREQ(ankle.unit, "deg");
  EXPECT_TRUE(std::isnan(t.quantities()[msg::TRACKED_CABLE_TENSION_N].rms()));
  EXPECT_NE(t.window_text().find("deg"), std::string::npos) << "the status line shows the quantity tracked last";
}

TEST(TrackingStats, TheCableDeviceInItsOwnTerms) {
  TrackingStats t;
  msg::ControllerState cs;
  cs.mode(msg::MODE_TRACKING);
  cs.law(msg::LAW_SWITCHED_CABLE);
  auto state = [&](msg::SubLaw sub, msg::TrackedVariable v, double reference, double measured) {
    cs.active_sublaw(sub);
    cs.tracked(v);
    cs.reference(reference);
    cs.measured(measured);
    cs.error(reference - measured);
    cs.cable_slack(v == msg::TRACKED_CABLE_TENSION_N && measured < 2.0);  // the law's own judgement
    t.on_state(cs, true);
  };
  // Tensioning: 40 N wanted, 36 N and 44 N measured, then the cable slack once (1 N).
  state(msg::SUBLAW_TENSIONING, msg::TRACKED_CABLE_TENSION_N, 40, 36);
  state(msg::SUBLAW_TENSIONING, msg::TRACKED_CABLE_TENSION_N, 40, 44);
  state(msg::SUBLAW_TENSIONING, msg::TRACKED_CABLE_TENSION_N, 40, 1);
  state(msg::SUBLAW_TENSIONING, msg::TRACKED_CABLE_TENSION_N, 40, 1);
  // Perturbation: 1 deg of ankle error.
  state(msg::SUBLAW_PERTURBATION, msg::TRACKED_ANKLE_ANGLE_RAD, 0.1, 0.1 - M_PI / 180);
  // Swing: the pretension follower's tension error is not the tensioning law's; slack again.
  state(msg::SUBLAW_SWING, msg::TRACKED_CABLE_TENSION_N, 10, 30);
  state(msg::SUBLAW_SWING, msg::TRACKED_CABLE_TENSION_N, 10, 0.5);
  const auto& tension = t.quantities()[msg::TRACKED_CABLE_TENSION_N];
  EXPECT_EQ(tension.n, 4u) << "only while tensioning";
  EXPECT_NEAR(tension.rms(), std::sqrt((16.0 + 16.0 + 39.0 * 39.0 * 2) / 4.0), 1e-9);
  EXPECT_STREQ(tension.unit, "N");
  EXPECT_NEAR(t.quantities()[msg::TRACKED_ANKLE_ANGLE_RAD].rms(), 1.0, 1e-9);
  EXPECT_EQ(t.slack_events(), 2u) << "one in tensioning, one in swing";
  EXPECT_EQ(t.slack_samples_tensioning(), 2u);
  EXPECT_EQ(t.sublaw_samples()[msg::SUBLAW_TENSIONING], 4u);
  EXPECT_EQ(t.sublaw_samples()[msg::SUBLAW_PERTURBATION], 1u);
  EXPECT_EQ(t.sublaw_samples()[msg::SUBLAW_SWING], 2u);
  EXPECT_EQ(t.sublaw_text(0.001),
            "perturbation 14.3 % (0.0 s), tensioning 57.1 % (0.0 s), swing 28.6 % (0.0 s); slack 2 events, 2 samples "
            "while tensioning");
  const std::string line = t.window_text();
  EXPECT_NE(line.find("ankle error (perturbation) rms   1.00 deg"), std::string::npos) << line;
  EXPECT_NE(line.find("tension error (tensioning) rms"), std::string::npos) << line;
  TrackingStats sea;
  EXPECT_EQ(sea.sublaw_text(0.001), "") << "the series-elastic device has no sub-laws";
  EXPECT_EQ(sea.window_text(), "tracking -") << "no state yet: the device's terms are not known";
  TrackingStats idle;
  cs.mode(msg::MODE_ZERO_OUTPUT);
  idle.on_state(cs, false);  // a cable law, disarmed
  EXPECT_NE(idle.window_text().find("ankle error (perturbation) rms     - deg"), std::string::npos)
      << idle.window_text();
}

// Issue 19's per-stride measures from the contracts alone: the tension band once T_d has been
// constant for 30 ms, and per perturbation window the ankle's own bump (q - q_h, once the onset
// blend is over) against the prescribed one.
TEST(TrackingStats, PerStrideTensionBandAndPerturbationPeak) {
  TrackingStats t(0.001);
  msg::ControllerState cs;
  cs.mode(msg::MODE_TRACKING);
  cs.law(msg::LAW_SWITCHED_CABLE);
  auto tension = [&](double td, double measured) {
    cs.active_sublaw(msg::SUBLAW_TENSIONING);
    cs.tracked(msg::TRACKED_CABLE_TENSION_N);
    cs.reference(td);
    cs.measured(measured);
    cs.error(td - measured);
    t.on_state(cs, true);
  };
  // The ramp (T_d rising) and the first 30 ms of the plateau are the transient: never counted.
  for (int k = 0; k < 30; ++k) tension(10.0 + k, 0.0);
  for (int k = 0; k < 30; ++k) tension(40.0, 0.0);
  EXPECT_EQ(t.tension_band().samples, 0u) << "still the transient";
  for (int k = 0; k < 90; ++k) tension(40.0, 36.0);  // 10 % low
  tension(40.0, 50.0);                               // 25 % high: outside the band
  EXPECT_EQ(t.tension_band().samples, 91u);
  EXPECT_EQ(t.tension_band().within_20_percent, 90u);
  EXPECT_NEAR(t.tension_band().max_relative_error, 0.25, 1e-12);

  auto perturbation = [&](double qh, double bump, double blend, double q) {
    cs.active_sublaw(msg::SUBLAW_PERTURBATION);
    cs.tracked(msg::TRACKED_ANKLE_ANGLE_RAD);
    cs.healthy_reference(qh);
    cs.perturbation_prescribed(bump);
    cs.reference(qh + bump + blend);
    cs.measured(q);
    cs.error(qh + bump + blend - q);
    t.on_state(cs, true);
  };
  auto swing = [&] {
    cs.active_sublaw(msg::SUBLAW_SWING);
    cs.tracked(msg::TRACKED_CABLE_TENSION_N);
    cs.reference(10.0);
    cs.measured(10.0);
    cs.error(0.0);
    t.on_state(cs, true);
  };
  // Stride 1: a 4 deg bump made to 3 deg (75 %); a large q - q_h while the onset blend runs does not count.
  perturbation(0.1, 0.0, 0.2, 0.3);
  perturbation(0.1, 0.02, 0.01, 0.35);
  perturbation(0.1, 0.0698, 0.0, 0.1 + 0.75 * 0.0698);
  perturbation(0.1, 0.03, 0.0, 0.12);
  swing();
  // Stride 2: made to 85 %. Stride 3: cut by a disarm before it ended: not a stride's measure.
  perturbation(0.05, 0.0698, 0.0, 0.05 + 0.85 * 0.0698);
  swing();
  perturbation(0.05, 0.0698, 0.0, 0.05);
  t.on_state(cs, false);
  swing();
  ASSERT_EQ(t.perturbation_peaks().windows, 2u);
  EXPECT_NEAR(t.perturbation_peaks().min_ratio, 0.75, 1e-9);
  EXPECT_NEAR(t.perturbation_peaks().mean_ratio, 0.8, 1e-9);
  EXPECT_EQ(t.stride_text(),
            "tension within +-20 % of T_d in 98.9 % of 91 settled samples (max 25.0 %); perturbation peak 75 % of the "
            "prescribed at least (mean 80 %) over 2 strides");
  EXPECT_EQ(TrackingStats().stride_text(), "") << "the series-elastic device has no strides of this kind";
}
