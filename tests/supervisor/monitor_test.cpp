// Every check of talus::safety::Monitor at its boundary: inside the limit nothing, just beyond it
// the right reason with value, limit, time and sample sequence; and how each one clears.
#include <gtest/gtest.h>

#include <cmath>

#include "safety_inputs.hpp"
#include "talus/safety/ankle.hpp"
#include "talus/safety/monitor.hpp"
#include "talus/safety/names.hpp"
#include "talus/safety/supervisor.hpp"

using namespace talus;
using namespace talus::safety;
using namespace talus::safety::test_inputs;

namespace {

// A monitor fed with everything healthy up to `now`.
struct Fixture {
  explicit Fixture(SupervisorParams p = params()) : mon(p) {}
  Monitor mon;
  ConditionList c, w;
  int64_t now = 1000 * kMs;
  uint64_t seq = 1;

  void healthy_step(const msg::SensorSample& s) {
    mon.on_sample(msg::DEVICE_LEFT, s, now);
    mon.on_command(msg::DEVICE_LEFT, command(s.sequence_number()), now);
    mon.on_heartbeat(hb(msg::ROLE_BRIDGE, "left"), now);
    mon.on_heartbeat(hb(msg::ROLE_CONTROLLER, "left"), now);
  }
  void healthy_run(int n) {
    for (int i = 0; i < n; ++i, ++seq, now += kMs) healthy_step(sea_sample(seq));
  }
  const ConditionList& eval() {
    mon.evaluate(now, kReal, c, w);
    return c;
  }
  std::string describe() {
    std::string s;
    for (const auto& t : c) s += std::string(reason_name(t.reason)) + ": " + t.detail.data() + "\n";
    return s;
  }
};

}  // namespace

TEST(AnkleConversion, InvertsThesisAppendixC) {
  for (double deg : {-25.0, -10.0, 0.0, 7.5, 15.0}) {
    const double th = deg * kDegToRad;
    const double z = -0.086 * std::sin(th);  // thesis App. C line 133
    EXPECT_NEAR(ankle_angle_from_heel_position_rad(z), th, 1e-12) << deg;
  }
  // Heel up (z > 0) is plantarflexion (negative angle).
  EXPECT_LT(ankle_angle_from_heel_position_rad(0.02), 0.0);
  // Outside the lever's reach: -+90 deg, beyond every limit; NaN stays NaN.
  EXPECT_DOUBLE_EQ(ankle_angle_from_heel_position_rad(0.2), -M_PI / 2);
  EXPECT_DOUBLE_EQ(ankle_angle_from_heel_position_rad(-0.2), M_PI / 2);
  EXPECT_TRUE(std::isnan(ankle_angle_from_heel_position_rad(std::nan(""))));
  // Velocity: d/dt(-L sin th) = -L cos th th'.
  const double th = 10 * kDegToRad, om = 3.0;
  EXPECT_NEAR(ankle_velocity_from_heel_velocity_radps(-0.086 * std::sin(th), -0.086 * std::cos(th) * om), om, 1e-12);
  EXPECT_TRUE(std::isfinite(ankle_velocity_from_heel_velocity_radps(0.086, 1.0)));
}

TEST(Thermal, MatchesTheFirstOrderSolution) {
  MotorThermalParams p;
  p.initial_fraction = 0.0;
  WindingThermalModel m(p);
  // Constant current I = 2 I_N: x(t) = 4 (1 - exp(-t/tau)); trips at t = tau ln(4/3) = 11.97 s.
  const double i = 2.0 * p.nominal_current_a;
  double t = 0;
  while (!m.over_limit() && t < 100) {
    m.step(i, 1e-3);
    t += 1e-3;
  }
  EXPECT_NEAR(t, p.time_constant_s * std::log(4.0 / 3.0), 2e-3);
  // At the nominal current it never trips (x -> 1 from below).
  WindingThermalModel n(p);
  for (int k = 0; k < 1000; ++k) n.step(p.nominal_current_a, 1.0);
  EXPECT_FALSE(n.over_limit());
  EXPECT_NEAR(n.equivalent_current_a(), p.nominal_current_a, 1e-6);
  // Cooling from 1: below the re-arm fraction after tau ln(1/0.8).
  WindingThermalModel c(p);
  c.reset(1.0);
  c.step(0.0, p.time_constant_s * std::log(1.0 / 0.8) * 0.99);
  EXPECT_FALSE(c.cool_enough_to_arm());
  c.step(0.0, p.time_constant_s * std::log(1.0 / 0.8) * 0.02);
  EXPECT_TRUE(c.cool_enough_to_arm());
  // A non-finite current does not poison the state.
  c.step(std::nan(""), 1.0);
  EXPECT_TRUE(std::isfinite(c.load_fraction()));
}

TEST(Monitor, HealthyRigHasNoConditionAndPassesPrearm) {
  Fixture f;
  f.healthy_run(100);
  EXPECT_TRUE(f.eval().empty()) << f.describe();
  const auto pre = f.mon.prearm(f.now, f.c);
  EXPECT_TRUE(pre.ok) << pre.first_failure.data();
}

TEST(Monitor, NothingReceivedYetListsWhatIsMissing) {
  Fixture f;
  f.eval();
  EXPECT_TRUE(f.c.contains(msg::TRIP_SAMPLE_STALE, msg::DEVICE_LEFT));
  EXPECT_TRUE(f.c.contains(msg::TRIP_COMMAND_STALE, msg::DEVICE_LEFT));
  EXPECT_TRUE(f.c.find(msg::TRIP_HEARTBEAT_LOST)) << f.describe();
  EXPECT_FALSE(f.mon.prearm(f.now, f.c).ok);
}

TEST(Monitor, AnkleAngleLimitsBothSidesAndWarningBand) {
  const auto L = params().series_elastic.ankle;
  struct Case {
    double theta;
    bool trip, warn;
  } cases[] = {{L.max_rad + 1e-4, true, false},
               {L.max_rad - 1e-4, false, true},
               {L.min_rad - 1e-4, true, false},
               {L.min_rad + 1e-4, false, true},
               {L.max_rad - L.warn_band_rad - 1e-4, false, false},
               {0.0, false, false}};
  for (const auto& k : cases) {
    Fixture f;
    f.healthy_run(10);
    f.healthy_step(sea_sample(f.seq, k.theta));
    f.eval();
    const Trip* t = f.c.find(msg::TRIP_ANKLE_ANGLE, msg::DEVICE_LEFT);
    EXPECT_EQ(t != nullptr, k.trip) << k.theta / kDegToRad << " deg\n" << f.describe();
    EXPECT_EQ(f.w.contains(msg::TRIP_ANKLE_ANGLE, msg::DEVICE_LEFT), k.warn) << k.theta / kDegToRad;
    if (t) {
      EXPECT_NEAR(t->value, k.theta, 1e-9);
      EXPECT_DOUBLE_EQ(t->limit, k.theta > 0 ? L.max_rad : L.min_rad);
      EXPECT_EQ(t->sample_sequence_number, f.seq);
      EXPECT_EQ(t->time_ns, kReal);
    }
    // The warning band blocks arming, without being a condition.
    if (k.warn) {
      EXPECT_FALSE(f.mon.prearm(f.now, f.c).ok);
    }
  }
}

TEST(Monitor, CableDeviceUsesTheMeasuredAngle) {
  Fixture f(params(msg::DEVICE_KIND_CABLE));
  auto s = cable_sample(1);
  s.ankle_angle_rad(16.0 * kDegToRad);
  s.heel_position_m(0.0);  // not used for the cable device
  f.healthy_step(s);
  f.eval();
  ASSERT_TRUE(f.c.find(msg::TRIP_ANKLE_ANGLE)) << f.describe();
  EXPECT_NEAR(f.c.find(msg::TRIP_ANKLE_ANGLE)->value, 16.0 * kDegToRad, 1e-12);
}

// One limit: a reading just inside passes, just beyond trips with value and limit.
struct LimitCase {
  const char* name;
  msg::TripReason reason;
  std::function<void(msg::SensorSample&, double)> set;
  double limit;
  msg::DeviceKind kind = msg::DEVICE_KIND_SERIES_ELASTIC;
};

TEST(Monitor, EverySampleLimitAtItsBoundary) {
  const auto sea = params().series_elastic;
  const auto cab = params().cable;
  const double L = sea.heel_lever_m;
  std::vector<LimitCase> cases = {
      {"ankle velocity", msg::TRIP_ANKLE_VELOCITY, [L](msg::SensorSample& s, double v) { s.heel_velocity_mps(-L * v); },
       sea.ankle_velocity_max_radps},
      {"spring deflection (potentiometer range)", msg::TRIP_SPRING_DEFLECTION,
       [](msg::SensorSample& s, double v) { s.spring_deflection_m(v); }, sea.spring_sensor_range_m},
      {"transmission max", msg::TRIP_TRANSMISSION_TRAVEL,
       [](msg::SensorSample& s, double v) { s.transmission_position_m(v); }, sea.transmission_max_m},
      {"transmission min", msg::TRIP_TRANSMISSION_TRAVEL,
       [](msg::SensorSample& s, double v) { s.transmission_position_m(v); }, sea.transmission_min_m},
      {"motor current peak", msg::TRIP_MOTOR_CURRENT_PEAK, [](msg::SensorSample& s, double v) { s.motor_current_a(v); },
       sea.motor_current_peak_a},
      {"motor current peak (negative)", msg::TRIP_MOTOR_CURRENT_PEAK,
       [](msg::SensorSample& s, double v) { s.motor_current_a(v); }, -sea.motor_current_peak_a},
      {"cable tension", msg::TRIP_CABLE_TENSION, [](msg::SensorSample& s, double v) { s.cable_tension_n(v); },
       cab.cable_tension_max_n, msg::DEVICE_KIND_CABLE},
      {"cable ankle velocity", msg::TRIP_ANKLE_VELOCITY,
       [](msg::SensorSample& s, double v) { s.ankle_velocity_radps(v); }, cab.ankle_velocity_max_radps,
       msg::DEVICE_KIND_CABLE},
  };
  for (const auto& k : cases) {
    for (double side : {-1.0, 1.0}) {  // -1: just inside, +1: just beyond
      const double v = k.limit * (1.0 + side * 1e-3);
      Fixture f(params(k.kind));
      auto s = k.kind == msg::DEVICE_KIND_CABLE ? cable_sample(1) : sea_sample(1);
      k.set(s, v);
      f.healthy_step(s);
      f.eval();
      const Trip* t = f.c.find(k.reason, msg::DEVICE_LEFT);
      if (side < 0) {
        EXPECT_FALSE(t) << k.name << " inside the limit\n" << f.describe();
      } else {
        ASSERT_TRUE(t) << k.name << " beyond the limit\n" << f.describe();
        EXPECT_NEAR(t->value, v, std::fabs(v) * 1e-9) << k.name;
        EXPECT_NEAR(std::fabs(t->limit), std::fabs(k.limit), 1e-12) << k.name;
        EXPECT_EQ(t->sample_sequence_number, 1u) << k.name;
      }
    }
  }
}

TEST(Monitor, SpringDeflectionMechanicalLimitWhenTheSensorReachesFurther) {
  auto p = params();
  p.series_elastic.spring_sensor_range_m = 0.050;  // a longer potentiometer
  Fixture f(p);
  auto s = sea_sample(1);
  s.spring_deflection_m(-0.0421);  // beyond 50 % of the 84 mm free length
  f.healthy_step(s);
  f.eval();
  const Trip* t = f.c.find(msg::TRIP_SPRING_DEFLECTION);
  ASSERT_TRUE(t) << f.describe();
  EXPECT_DOUBLE_EQ(t->limit, -0.042);
}

TEST(Monitor, CommandedCurrentAndControllerFault) {
  const double lim = params().series_elastic.commanded_current_max_a;
  for (double i : {lim * 0.999, lim * 1.001, -lim * 1.001}) {
    Fixture f;
    f.healthy_run(5);
    f.mon.on_command(msg::DEVICE_LEFT, command(f.seq - 1, i), f.now);
    f.eval();
    const Trip* t = f.c.find(msg::TRIP_COMMANDED_CURRENT);
    EXPECT_EQ(t != nullptr, std::fabs(i) > lim) << i;
    if (t) {
      EXPECT_DOUBLE_EQ(t->value, i);
    }
  }
  Fixture f;
  f.healthy_run(5);
  auto c = command(f.seq - 1);
  c.mode(msg::MODE_FAULT);
  f.mon.on_command(msg::DEVICE_LEFT, c, f.now);
  EXPECT_TRUE(f.eval().contains(msg::TRIP_CONTROLLER_FAULT, msg::DEVICE_LEFT)) << f.describe();
  // An unhealthy controller heartbeat is a controller fault too.
  Fixture g;
  g.healthy_run(5);
  g.mon.on_heartbeat(hb(msg::ROLE_CONTROLLER, "left", false), g.now);
  const auto& gc = g.eval();
  ASSERT_TRUE(gc.find(msg::TRIP_CONTROLLER_FAULT)) << g.describe();
  EXPECT_NE(std::string(gc.find(msg::TRIP_CONTROLLER_FAULT)->detail.data()).find("law diverged"), std::string::npos);
}

TEST(Monitor, NonFiniteAnywhereInTheSample) {
  // Every double of SensorSample (and of its truth when present), one at a time.
  std::vector<std::function<void(msg::SensorSample&)>> poison = {
      [](auto& s) { s.transmission_position_m(NAN); },
      [](auto& s) { s.transmission_velocity_mps(INFINITY); },
      [](auto& s) { s.heel_position_m(NAN); },
      [](auto& s) { s.heel_velocity_mps(NAN); },
      [](auto& s) { s.spring_deflection_m(NAN); },
      [](auto& s) { s.motor_current_a(-INFINITY); },
      [](auto& s) { s.arch_fsr_v(NAN); },
      [](auto& s) { s.ankle_angle_rad(NAN); },
      [](auto& s) { s.ankle_velocity_radps(NAN); },
      [](auto& s) { s.motor_angle_rad(NAN); },
      [](auto& s) { s.motor_velocity_radps(NAN); },
      [](auto& s) { s.cable_tension_n(NAN); },
      [](auto& s) { s.heel_fsr_v(NAN); },
      [](auto& s) { s.toe_fsr_v(NAN); },
      [](auto& s) { s.applied_current_a(NAN); },
      [](auto& s) {
        s.truth().present(true);
        s.truth().disturbance_n(NAN);
      },
      [](auto& s) {
        s.truth().present(true);
        s.truth().heel_position_m(NAN);
      },
  };
  for (std::size_t i = 0; i < poison.size(); ++i) {
    Fixture f;
    f.healthy_run(3);
    auto s = sea_sample(f.seq);
    poison[i](s);
    f.healthy_step(s);
    f.eval();
    ASSERT_FALSE(f.c.empty()) << "field " << i;
    EXPECT_EQ(f.c[0].reason, msg::TRIP_NON_FINITE) << "field " << i << ": non-finite ranks first\n" << f.describe();
  }
  // A non-finite value in the truth of a sample without truth is not looked at.
  Fixture f;
  auto s = sea_sample(1);
  s.truth().disturbance_n(NAN);
  f.healthy_step(s);
  EXPECT_TRUE(f.eval().empty()) << f.describe();
}

TEST(Monitor, NonFiniteCommandAndInvalidChannels) {
  for (int field = 0; field < 3; ++field) {
    Fixture f;
    f.healthy_run(3);
    auto c = command(f.seq - 1);
    if (field == 0) c.motor_current_a(NAN);
    if (field == 1) c.force_n(INFINITY);
    if (field == 2) c.torque_nm(NAN);
    f.mon.on_command(msg::DEVICE_LEFT, c, f.now);
    EXPECT_TRUE(f.eval().contains(msg::TRIP_NON_FINITE, msg::DEVICE_LEFT)) << field;
  }
  Fixture f;
  auto s = sea_sample(1);
  s.valid().spring(false);
  f.healthy_step(s);
  f.eval();
  ASSERT_TRUE(f.c.find(msg::TRIP_NON_FINITE)) << f.describe();
  EXPECT_NE(std::string(f.c.find(msg::TRIP_NON_FINITE)->detail.data()).find("spring"), std::string::npos);
  Fixture g;
  auto k = sea_sample(1);
  k.device_kind(msg::DEVICE_KIND_CABLE);  // a bridge running the wrong backend
  g.healthy_step(k);
  EXPECT_TRUE(g.eval().find(msg::TRIP_NON_FINITE)) << g.describe();
}

TEST(Monitor, SampleAndCommandStaleness) {
  const auto T = params().timing;
  Fixture f;
  f.healthy_run(10);
  f.now += T.sample_stale_ns - kMs;  // last step advanced now by 1 ms already
  EXPECT_FALSE(f.eval().find(msg::TRIP_SAMPLE_STALE)) << f.describe();
  f.now += 2 * kMs;
  f.eval();
  const Trip* t = f.c.find(msg::TRIP_SAMPLE_STALE);
  ASSERT_TRUE(t) << f.describe();
  EXPECT_GT(t->value, t->limit);
  EXPECT_TRUE(f.c.find(msg::TRIP_COMMAND_STALE));
  EXPECT_LT(reason_rank(msg::TRIP_SAMPLE_STALE), reason_rank(msg::TRIP_COMMAND_STALE))
      << "a dead bridge is reported as such";
  EXPECT_EQ(f.c[0].reason, msg::TRIP_SAMPLE_STALE);

  // A controller answering too old a sample (fresh in time, late in samples).
  Fixture g;
  g.healthy_run(50);
  const uint64_t old = g.seq - 1 - T.command_max_age_samples - 1;
  g.mon.on_sample(msg::DEVICE_LEFT, sea_sample(g.seq), g.now);
  g.mon.on_command(msg::DEVICE_LEFT, command(old), g.now);
  g.eval();
  ASSERT_TRUE(g.c.find(msg::TRIP_COMMAND_STALE)) << g.describe();
}

TEST(Monitor, HeartbeatsOfRequiredProcesses) {
  const auto T = params().timing;
  Fixture f;
  f.healthy_run(10);
  // Samples and commands keep coming, the controller's heartbeats stop.
  for (int i = 0; i < 600; ++i, ++f.seq, f.now += kMs) {
    f.mon.on_sample(msg::DEVICE_LEFT, sea_sample(f.seq), f.now);
    f.mon.on_command(msg::DEVICE_LEFT, command(f.seq), f.now);
    f.mon.on_heartbeat(hb(msg::ROLE_BRIDGE, "left"), f.now);
  }
  f.eval();
  const Trip* t = f.c.find(msg::TRIP_HEARTBEAT_LOST);
  ASSERT_TRUE(t) << f.describe();
  EXPECT_GT(t->value, T.heartbeat_timeout_ns * 1e-9);
  EXPECT_NE(std::string(t->detail.data()).find("controller left"), std::string::npos) << t->detail.data();
  // A heartbeat of some other process does not stand in for it.
  f.mon.on_heartbeat(hb(msg::ROLE_CONTROLLER, "right"), f.now);
  EXPECT_TRUE(f.eval().find(msg::TRIP_HEARTBEAT_LOST));
  f.mon.on_heartbeat(hb(msg::ROLE_CONTROLLER, "left"), f.now);
  EXPECT_FALSE(f.eval().find(msg::TRIP_HEARTBEAT_LOST)) << f.describe();
}

TEST(Monitor, DdsLivelinessHoldAndDeadlineWindow) {
  const auto T = params().timing;
  Fixture f;
  f.healthy_run(10);
  DdsCounters c;
  f.mon.on_dds(c, f.now);  // baseline
  c.heartbeat_liveliness_lost = 1;
  f.mon.on_dds(c, f.now);
  f.healthy_run(1);
  EXPECT_TRUE(f.eval().find(msg::TRIP_LIVELINESS_LOST)) << f.describe();
  f.now += T.liveliness_hold_ns;
  f.healthy_run(1);
  EXPECT_FALSE(f.eval().find(msg::TRIP_LIVELINESS_LOST)) << "held for liveliness_hold only";

  // Deadline misses, counted from arrival gaps: a gap of g is floor(g / deadline) misses, up to
  // the maximum in the window is tolerated, one more trips. Gaps of 2.5 periods count 2 each;
  // arrivals within the deadline count none.
  Fixture g;
  g.healthy_run(5);
  const int64_t gap = T.deadline_ns * 5 / 2;
  for (uint32_t i = 0; i < T.deadline_misses_max / 2; ++i) {
    g.now += gap - kMs;  // healthy_run advanced it by 1 ms already
    g.healthy_run(1);
    g.now += T.deadline_ns - kMs - 1;  // just inside the deadline: no miss
    g.healthy_run(1);
  }
  EXPECT_FALSE(g.eval().find(msg::TRIP_DEADLINE_MISSED)) << g.describe();
  g.now += T.deadline_ns - kMs;  // exactly one period: one more miss
  g.healthy_run(1);
  const Trip* t = g.eval().find(msg::TRIP_DEADLINE_MISSED);
  ASSERT_TRUE(t) << g.describe();
  EXPECT_DOUBLE_EQ(t->value, T.deadline_misses_max + 1.0);
  EXPECT_NE(std::string(t->detail.data()).find("sensor_sample"), std::string::npos) << t->detail.data();
  // A lockstep bridge (loop period 0) ticks when answered: its deadline misses are not counted.
  HeartbeatInput lockstep = hb(msg::ROLE_BRIDGE, "left");
  lockstep.loop_period_ns = 0;
  g.mon.on_heartbeat(lockstep, g.now);
  EXPECT_FALSE(g.eval().find(msg::TRIP_DEADLINE_MISSED)) << g.describe();
  g.mon.on_heartbeat(hb(msg::ROLE_BRIDGE, "left"), g.now);
  EXPECT_TRUE(g.eval().find(msg::TRIP_DEADLINE_MISSED));
  // They age out of the window while samples keep their deadline.
  for (int i = 0; i < 1100; ++i) g.healthy_run(1);
  EXPECT_FALSE(g.eval().find(msg::TRIP_DEADLINE_MISSED)) << g.describe();

  // Commands are counted on their own: a controller answering late trips with the samples on time.
  Fixture h;
  h.healthy_run(5);
  for (uint32_t i = 0; i <= T.deadline_misses_max; ++i) {
    for (int k = 0; k < 6; ++k, ++h.seq, h.now += kMs) h.mon.on_sample(msg::DEVICE_LEFT, sea_sample(h.seq), h.now);
    h.mon.on_command(msg::DEVICE_LEFT, command(h.seq - 1), h.now);  // one per 6 ms: one miss each
    h.mon.on_heartbeat(hb(msg::ROLE_BRIDGE, "left"), h.now);
    h.mon.on_heartbeat(hb(msg::ROLE_CONTROLLER, "left"), h.now);
  }
  const Trip* u = h.eval().find(msg::TRIP_DEADLINE_MISSED);
  ASSERT_TRUE(u) << h.describe();
  EXPECT_NE(std::string(u->detail.data()).find("actuator_command"), std::string::npos) << u->detail.data();
}

TEST(Monitor, ThermalTripOnMeasuredCurrent) {
  auto p = params();
  p.series_elastic.thermal.initial_fraction = 0.99;
  Fixture f(p);
  const double i = 2.0 * p.series_elastic.thermal.nominal_current_a;  // 11.5 A measured (peak limit aside)
  for (int k = 0; k < 2000 && !f.eval().find(msg::TRIP_MOTOR_CURRENT_THERMAL); ++k, ++f.seq, f.now += kMs) {
    auto s = sea_sample(f.seq);
    s.motor_current_a(i);
    f.healthy_step(s);
  }
  const Trip* t = f.c.find(msg::TRIP_MOTOR_CURRENT_THERMAL);
  ASSERT_TRUE(t) << f.describe();
  EXPECT_GT(t->value, t->limit);
  EXPECT_NEAR(t->limit, p.series_elastic.thermal.nominal_current_a, 1e-9);
  // 0.99 -> 1.0 at 4 x (I/I_N)^2: dt = tau ln((4 - 0.99) / 3) = 0.138 s of device time.
  EXPECT_NEAR(static_cast<double>(f.seq), 139.0, 3.0);
}

TEST(Monitor, StuckSensorWhileTheMotorMovesAndHowItClears) {
  const auto sp = params().series_elastic.stuck;
  Fixture f;
  f.healthy_run(5);
  // The nut moves 0.1 mm per ms, the potentiometer reading is frozen.
  int ms = 0;
  for (; ms < 200 && !f.eval().find(msg::TRIP_STUCK_SENSOR); ++ms, ++f.seq, f.now += kMs) {
    auto s = sea_sample(f.seq);
    s.spring_deflection_m(0.001);
    s.transmission_position_m(1e-4 * ms);
    f.healthy_step(s);
  }
  ASSERT_TRUE(f.c.find(msg::TRIP_STUCK_SENSOR)) << f.describe();
  EXPECT_NEAR(ms, sp.window_s * 1e3 + 1, 2) << "after the window";
  char why[128];
  EXPECT_FALSE(f.mon.cleared(*f.c.find(msg::TRIP_STUCK_SENSOR), f.now, f.c, why, sizeof(why)));
  // Motor stopped, reading still frozen: the evidence stands (it moved, the reading did not),
  // so the condition holds and cannot be cleared.
  const Trip latched = *f.c.find(msg::TRIP_STUCK_SENSOR);
  for (int k = 0; k < 100; ++k, ++f.seq, f.now += kMs) {
    auto s = sea_sample(f.seq);
    s.spring_deflection_m(0.001);
    s.transmission_position_m(1e-4 * ms);
    f.healthy_step(s);
  }
  EXPECT_TRUE(f.eval().find(msg::TRIP_STUCK_SENSOR));
  EXPECT_FALSE(f.mon.cleared(latched, f.now, f.c, why, sizeof(why)));
  EXPECT_NE(std::string(why).find("unchanged"), std::string::npos) << why;
  // The reading lives again: no condition, cleared.
  f.healthy_run(3);
  EXPECT_FALSE(f.eval().find(msg::TRIP_STUCK_SENSOR));
  EXPECT_TRUE(f.mon.cleared(latched, f.now, f.c, why, sizeof(why))) << why;

  // Frozen reading with the motor still: not stuck (nothing says it should change).
  Fixture g;
  for (int k = 0; k < 200; ++k, ++g.seq, g.now += kMs) {
    auto s = sea_sample(g.seq);
    s.spring_deflection_m(0.001);
    g.healthy_step(s);
  }
  EXPECT_FALSE(g.eval().find(msg::TRIP_STUCK_SENSOR)) << g.describe();
}

TEST(Monitor, ClearNeedsFreshEvidence) {
  Fixture f;
  f.healthy_run(10);
  f.healthy_step(sea_sample(f.seq, -30 * kDegToRad));
  const Trip latched = *f.eval().find(msg::TRIP_ANKLE_ANGLE);
  char why[128];
  EXPECT_FALSE(f.mon.cleared(latched, f.now, f.c, why, sizeof(why)));
  EXPECT_NE(std::string(why).find("ankle angle"), std::string::npos) << why;
  // The bridge dies with the ankle back in range: no fresh sample, no proof.
  f.now += 1000 * kMs;
  f.eval();
  EXPECT_FALSE(f.mon.cleared(latched, f.now, f.c, why, sizeof(why)));
  EXPECT_NE(std::string(why).find("no fresh sample"), std::string::npos) << why;
  f.healthy_run(3);
  f.eval();
  EXPECT_TRUE(f.mon.cleared(latched, f.now, f.c, why, sizeof(why))) << why;
}

TEST(Monitor, PrearmChecksBeyondConditions) {
  // Winding still warm.
  auto p = params();
  p.series_elastic.thermal.initial_fraction = 0.9;
  Fixture f(p);
  f.healthy_run(10);
  EXPECT_TRUE(f.eval().empty()) << f.describe();
  auto pre = f.mon.prearm(f.now, f.c);
  EXPECT_FALSE(pre.ok);
  EXPECT_NE(std::string(pre.first_failure.data()).find("warm"), std::string::npos) << pre.first_failure.data();
  // Another supervisor on the domain.
  Fixture g;
  g.healthy_run(10);
  HeartbeatInput other = hb(msg::ROLE_SUPERVISOR, "main");
  other.pid = 4242;
  g.mon.on_heartbeat(other, g.now);
  pre = g.mon.prearm(g.now, g.eval());
  EXPECT_FALSE(pre.ok);
  EXPECT_NE(std::string(pre.first_failure.data()).find("4242"), std::string::npos) << pre.first_failure.data();
  // Its own heartbeat is not "another supervisor".
  Fixture h;
  h.healthy_run(10);
  HeartbeatInput self = hb(msg::ROLE_SUPERVISOR, "main");
  self.pid = 100;
  h.mon.on_heartbeat(self, h.now);
  EXPECT_TRUE(h.mon.prearm(h.now, h.eval()).ok);
}

TEST(Monitor, ASecondBridgeOrControllerForADeviceIsACondition) {
  Fixture f;
  f.healthy_run(10);
  DdsCounters c;
  c.sample_writers = {1, -1};
  c.command_writers = {1, -1};
  f.mon.on_dds(c, f.now);
  EXPECT_TRUE(f.eval().empty()) << f.describe();
  EXPECT_TRUE(f.mon.prearm(f.now, f.c).ok);

  c.command_writers[0] = 2;
  f.mon.on_dds(c, f.now);
  const Trip* t = f.eval().find(msg::TRIP_DUPLICATE_PUBLISHER, msg::DEVICE_LEFT);
  ASSERT_TRUE(t) << f.describe();
  EXPECT_EQ(t->value, 2.0);
  EXPECT_EQ(t->limit, 1.0);
  EXPECT_NE(std::string(t->detail.data()).find("2 publishers of left commands: a second controller"), std::string::npos)
      << t->detail.data();
  EXPECT_FALSE(f.mon.prearm(f.now, f.c).ok);
  char why[128];
  EXPECT_FALSE(f.mon.cleared(*t, f.now, f.c, why, sizeof(why)));

  c.command_writers[0] = 1;
  c.sample_writers[0] = 3;
  f.mon.on_dds(c, f.now);
  t = f.eval().find(msg::TRIP_DUPLICATE_PUBLISHER, msg::DEVICE_LEFT);
  ASSERT_TRUE(t) << f.describe();
  EXPECT_NE(std::string(t->detail.data()).find("3 publishers of left sensor samples: a second bridge"),
            std::string::npos)
      << t->detail.data();

  // One of each again: clears on the next fresh sample.
  c.sample_writers[0] = 1;
  f.mon.on_dds(c, f.now);
  const Trip latched = *t;
  f.healthy_run(1);
  f.eval();
  EXPECT_FALSE(f.c.find(msg::TRIP_DUPLICATE_PUBLISHER)) << f.describe();
  EXPECT_TRUE(f.mon.cleared(latched, f.now, f.c, why, sizeof(why))) << why;
}

// A SafetyStatus writer besides the supervisor's own (a second supervisor, or a peer forging
// ARMED): bridges and controllers zero on it, the supervisor says why and blocks arming.
TEST(Monitor, AnotherSafetyStatusWriterIsACondition) {
  Fixture f;
  f.healthy_run(10);
  DdsCounters c;
  c.foreign_status_writers = 0;
  f.mon.on_dds(c, f.now);
  EXPECT_TRUE(f.eval().empty()) << f.describe();
  c.foreign_status_writers = 1;
  f.mon.on_dds(c, f.now);
  const Trip* t = f.eval().find(msg::TRIP_DUPLICATE_PUBLISHER, msg::DEVICE_LEFT);
  ASSERT_TRUE(t) << f.describe();
  EXPECT_EQ(t->value, 1.0);
  EXPECT_NE(std::string(t->detail.data()).find("other SafetyStatus writer"), std::string::npos) << t->detail.data();
  EXPECT_FALSE(f.mon.prearm(f.now, f.c).ok);
  const Trip latched = *t;
  char why[128];
  EXPECT_FALSE(f.mon.cleared(latched, f.now, f.c, why, sizeof(why)));
  c.foreign_status_writers = 0;
  f.mon.on_dds(c, f.now);
  f.healthy_run(1);
  f.eval();
  EXPECT_FALSE(f.c.find(msg::TRIP_DUPLICATE_PUBLISHER)) << f.describe();
  EXPECT_TRUE(f.mon.cleared(latched, f.now, f.c, why, sizeof(why))) << why;
}

TEST(Monitor, EventLogFailureIsARecorderFaultUntilAWriteSucceeds) {
  Fixture f;
  f.healthy_run(10);
  f.mon.on_log_result(false, "write to x: No space left on device", f.now);
  const Trip* t = f.eval().find(msg::TRIP_RECORDER_FAULT);
  ASSERT_TRUE(t) << f.describe();
  EXPECT_NE(std::string(t->detail.data()).find("No space"), std::string::npos);
  f.mon.on_log_result(true, "", f.now);
  EXPECT_FALSE(f.eval().find(msg::TRIP_RECORDER_FAULT));
}

TEST(Monitor, ConditionsAreRanked) {
  Fixture f;
  f.healthy_run(5);
  auto s = sea_sample(f.seq, 20 * kDegToRad);  // angle beyond
  s.motor_current_a(9.0);                      // peak beyond
  s.hw_estop_active(true);                     // and the e-stop pressed
  f.healthy_step(s);
  f.eval();
  ASSERT_GE(f.c.size(), 3u) << f.describe();
  EXPECT_EQ(f.c[0].reason, msg::TRIP_HARDWARE_ESTOP);
  EXPECT_EQ(f.c[1].reason, msg::TRIP_ANKLE_ANGLE);
  EXPECT_EQ(f.c[2].reason, msg::TRIP_MOTOR_CURRENT_PEAK);
  for (std::size_t i = 1; i < f.c.size(); ++i) EXPECT_LE(reason_rank(f.c[i - 1].reason), reason_rank(f.c[i].reason));
}

TEST(Supervisor, TripsOnTheSampleThatViolatesAndMarksItEvaluated) {
  Supervisor sup(params());
  TransitionList out;
  sup.start({}, kReal);
  int64_t now = 1000 * kMs;
  uint64_t seq = 1;
  auto feed = [&](const msg::SensorSample& s) {
    sup.on_sample(msg::DEVICE_LEFT, s, now);
    sup.on_command(msg::DEVICE_LEFT, command(s.sequence_number()), now);
    sup.on_heartbeat(hb(msg::ROLE_BRIDGE, "left"), now);
    sup.on_heartbeat(hb(msg::ROLE_CONTROLLER, "left"), now);
    sup.mark_evaluated(msg::DEVICE_LEFT);
    sup.evaluate(now, kReal, out);
    now += kMs;
  };
  for (; seq < 20; ++seq) feed(sea_sample(seq));
  OperatorInput in = arm_request();
  const Decision d = sup.decide(in, now, kReal);
  ASSERT_TRUE(d.accepted) << d.reason.data();
  sup.commit(d, kReal);
  ASSERT_EQ(sup.state(), msg::SAFETY_STATE_ARMED);
  for (; seq < 30; ++seq) feed(sea_sample(seq));
  EXPECT_EQ(sup.state(), msg::SAFETY_STATE_ARMED);
  feed(sea_sample(seq, -26 * kDegToRad));  // the violating sample
  EXPECT_EQ(sup.state(), msg::SAFETY_STATE_TRIPPED);
  EXPECT_EQ(sup.evaluated()[0], seq) << "the verdict names the sample it covers";
  ASSERT_EQ(out.size, 1u);
  EXPECT_EQ(out.items[0].cause.reason, msg::TRIP_ANKLE_ANGLE);
  EXPECT_EQ(out.items[0].cause.sample_sequence_number, seq);
  // Reset refused while the ankle stays beyond, accepted once a fresh sample shows it back.
  in.command = msg::OPERATOR_RESET;
  EXPECT_FALSE(sup.decide(in, now, kReal).accepted);
  feed(sea_sample(++seq));
  const Decision r = sup.decide(in, now, kReal);
  EXPECT_TRUE(r.accepted) << r.reason.data();
  sup.commit(r, kReal);
  EXPECT_EQ(sup.state(), msg::SAFETY_STATE_DISARMED);
}
