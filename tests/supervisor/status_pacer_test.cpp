// safety::StatusPacer: which per-sample verdicts leave at once (anything a reader acts on
// changed, or a bridge waits for each verdict) and which wait for the next 200 Hz tick.
#include <gtest/gtest.h>

#include "safety_inputs.hpp"
#include "talus/safety/status_pacer.hpp"

using namespace talus;
using namespace talus::safety;
using namespace talus::safety::test_inputs;

namespace {

struct Rig {
  Supervisor sup{params()};
  StatusPacer pacer;
  TransitionList out;
  int64_t now = 1000 * kMs;
  uint64_t seq = 1;

  Rig() { sup.start({}, kReal); }
  // One sample and its command, evaluated; true if its verdict would be published at once.
  bool step(double theta, int64_t bridge_period_ns = 1'000'000) {
    HeartbeatInput bridge = hb(msg::ROLE_BRIDGE, "left");
    bridge.loop_period_ns = bridge_period_ns;
    sup.on_heartbeat(bridge, now);
    sup.on_heartbeat(hb(msg::ROLE_CONTROLLER, "left"), now);
    sup.on_sample(msg::DEVICE_LEFT, sea_sample(seq, theta), now);
    sup.on_command(msg::DEVICE_LEFT, command(seq), now);
    sup.mark_evaluated(msg::DEVICE_LEFT);
    sup.evaluate(now, kReal, out);
    ++seq;
    now += kMs;
    const bool due =
        out.size || pacer.sample_verdict_due(digest_of(sup), sup.monitor().bridge_waits_per_sample(msg::DEVICE_LEFT));
    if (due) pacer.published(digest_of(sup));
    return due;
  }
  void arm() {
    const Decision d = sup.decide(arm_request(), now, kReal);
    ASSERT_TRUE(d.accepted) << d.reason.data();
    sup.commit(d, kReal);
    pacer.published(digest_of(sup));  // the process publishes every transition
  }
};

TEST(StatusPacer, SteadyVerdictsWaitForTheTickAndAChangeLeavesAtOnce) {
  Rig r;
  EXPECT_TRUE(r.step(0.0)) << "nothing published yet";
  for (int i = 0; i < 30; ++i) r.step(0.0);  // pre-arm settles (it may change while inputs arrive)
  ASSERT_NO_FATAL_FAILURE(r.arm());
  int at_once = 0;
  for (int i = 0; i < 200; ++i) at_once += r.step(0.01 * (i % 7));  // values vary, verdict does not
  EXPECT_EQ(at_once, 0);
  EXPECT_GE(r.pacer.sample_verdicts_deferred(), 200u);
  // The violating sample: a transition (TRIPPED), published on that very sample.
  EXPECT_TRUE(r.step(-26 * kDegToRad));
  EXPECT_EQ(r.sup.state(), msg::SAFETY_STATE_TRIPPED);
  // Still beyond the limit: the same active trip, nothing new.
  EXPECT_FALSE(r.step(-26 * kDegToRad));
  // Back inside: the active trip clears (latched stays), which readers see at once.
  EXPECT_TRUE(r.step(0.0));
  EXPECT_FALSE(r.step(0.0));
}

TEST(StatusPacer, EveryVerdictLeavesAtOnceForABridgeThatWaitsForIt) {
  Rig r;
  for (int i = 0; i < 30; ++i) r.step(0.0);
  const uint64_t before = r.pacer.sample_verdicts_at_once();
  for (int i = 0; i < 50; ++i) EXPECT_TRUE(r.step(0.0, 0)) << "lockstep bridge (loop period 0), sample " << i;
  EXPECT_EQ(r.pacer.sample_verdicts_at_once() - before, 50u);
  // Not known yet (no bridge heartbeat): as if it waited.
  Supervisor fresh{params()};
  EXPECT_TRUE(fresh.monitor().bridge_waits_per_sample(msg::DEVICE_LEFT));
}

TEST(StatusDigest, IsWhatReadersActOnNotValuesOrTexts) {
  Rig a;
  for (int i = 0; i < 30; ++i) a.step(0.0);
  a.step(-26 * kDegToRad);  // arms nothing: DISARMED with an active ankle condition
  const StatusDigest d1 = digest_of(a.sup);
  ASSERT_GE(d1.active_count, 1u);
  a.step(-27 * kDegToRad);  // another value, same condition
  EXPECT_EQ(digest_of(a.sup), d1);
  a.step(0.0);
  EXPECT_NE(digest_of(a.sup), d1);
  StatusDigest other_device = d1;
  other_device.active[0] ^= 1u;  // the same reason on the other device
  EXPECT_NE(other_device, d1);
  StatusDigest prearm = d1;
  prearm.prearm_ok = !prearm.prearm_ok;
  EXPECT_NE(prearm, d1);
}

}  // namespace
