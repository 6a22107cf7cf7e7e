// Arming is safe at any moment (issue 12): the shipped laws, armed at 200 random moments of the
// simulated gait (stance, swing, moving, resting on an end stop, with and without the ground
// reaction), in the rig's composition (bridge backend + OutputGate + DeviceController, no DDS):
// no law fault; the commanded current never steps by more than the configured slew and stays
// inside the arming ramp; tracking converges within one stride. And through an operator's session
// of short armings (e-stop, reset, re-arm) nothing trips the supervisor's own checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "bridge_config.hpp"
#include "bridge_tick.hpp"
#include "controller_config.hpp"
#include "device_controller.hpp"
#include "safety_config.hpp"
#include "talus/safety/device_watch.hpp"

using namespace talus;

namespace {

struct Setup {
  const char* name;
  const char* law;                          // controller.yaml law override
  bool cable;                               // sim-cable backend, cable device
  bool disturbance;                         // sim-sea ground reaction on
  int arms;                                 // random arming moments
  int phase_model_harmonics = -1;           // adaptive phase model override (-1: controller.yaml's)
  double phase_model_max_saturated = -1.0;  // and its anti-windup fraction (-1: controller.yaml's)
  double spring_guard_m = -1.0;             // output.spring_guard_m override (-1: controller.yaml's)
};

struct Stats {
  double sum_sq[3] = {0, 0, 0};
  uint64_t n[3] = {0, 0, 0};
  void add(const msg::ControllerState& st) {
    const int k = static_cast<int>(st.tracked());
    if (k < 0 || k > 2 || !std::isfinite(st.error())) return;
    sum_sq[k] += st.error() * st.error();
    ++n[k];
  }
  double rms(int k) const { return n[k] ? std::sqrt(sum_sq[k] / static_cast<double>(n[k])) : 0.0; }
};

// One device's software, ticked offline: what talus-bridge and talus-controller do per sample.
class Rig {
 public:
  explicit Rig(const Setup& s, unsigned seed) {
    const std::string dir = std::string(TALUS_SOURCE_DIR) + "/config";
    SystemConfig sys = load_system_config(dir + "/talus.yaml");
    if (s.cable) sys.devices.front().kind = msg::DEVICE_KIND_CABLE;
    bc_ = bridge::load_bridge_config(dir + "/bridge.yaml", sys, "", s.cable ? "sim-cable" : "sim-sea");
    bc_.sim_sea.world.sim.sensors.seed = seed;
    bc_.sim_cable.seed = seed;
    if (!s.disturbance) bc_.sim_sea.world.disturbance_on = false;
    cc_ = controller::load_controller_config(dir + "/controller.yaml", sys, "", s.law);
    if (s.phase_model_harmonics >= 0) cc_.adaptive.phase_model.harmonics = s.phase_model_harmonics;
    if (s.phase_model_max_saturated >= 0.0)
      cc_.adaptive.phase_model.max_saturated_fraction = s.phase_model_max_saturated;
    if (s.spring_guard_m >= 0.0) cc_.output.spring_guard_m = s.spring_guard_m;
    backend_ = bridge::make_backend(bc_);
    bridge::GateParams gp = bc_.gate;
    gp.assume_armed_for_tests = true;  // the supervisor's verdict is the test's `enabled`
    gate_ = std::make_unique<bridge::OutputGate>(bc_.device.id, gp);
    law_ = std::make_unique<controller::DeviceController>(cc_, cc_.law);
  }

  // One tick; returns the command's current.
  double tick(bool enabled) {
    ++k_;
    EXPECT_TRUE(backend_->read(s_));
    const int64_t now = static_cast<int64_t>(k_) * bc_.period_ns;
    bridge::stamp_sample(s_, bc_.device.id, k_, last_, *gate_, *backend_, 0);
    const controller::Answer a = law_->answer(s_, enabled, st_);
    if (a.newly_faulted) fault_ = law_->fault_reason();
    controller::fill_answer(cc_.device.id, s_, k_, law_->law(), a, law_->fault_reason(), s_.hw_time_ns(), c_, st_);
    gate_->on_command(bridge::command_input(c_, now));
    last_ = gate_->decide(now, k_, s_.hw_estop_active());
    backend_->write(bridge::ActuatorFrame{last_.current_a, last_.gate == msg::GATE_OPEN});
    return c_.motor_current_a();
  }

  const msg::SensorSample& sample() const { return s_; }
  const msg::ActuatorCommand& command() const { return c_; }
  int64_t now_ns() const { return static_cast<int64_t>(k_) * bc_.period_ns; }
  uint64_t spring_guard_ticks() const { return law_->spring_guard_ticks(); }
  const msg::ControllerState& state() const { return st_; }
  const controller::ControllerConfig& cc() const { return cc_; }
  double period_s() const { return static_cast<double>(bc_.period_ns) * 1e-9; }
  double limit_a() const {
    return cc_.device.kind == msg::DEVICE_KIND_CABLE ? cc_.switched_cable.actuator.current_limit_a
                                                     : cc_.actuator.current_limit_a;
  }
  const std::string& fault() const { return fault_; }
  double stride_s() const { return s_.truth().stride_period_s() > 0 ? s_.truth().stride_period_s() : 1.1; }

 private:
  bridge::BridgeConfig bc_;
  controller::ControllerConfig cc_;
  std::unique_ptr<bridge::Backend> backend_;
  std::unique_ptr<bridge::OutputGate> gate_;
  std::unique_ptr<controller::DeviceController> law_;
  msg::SensorSample s_;
  msg::ActuatorCommand c_;
  msg::ControllerState st_;
  bridge::GateDecision last_{};
  uint64_t k_ = 0;
  std::string fault_;
};

// One random arming: disarmed for a random while (the unpowered plant moves, falls, rests on a
// stop), then armed for two strides; on_tick(k, current_a, t_s, stride_s, phase) after every armed
// tick (it stops at a fatal failure), phase the true gait phase at the arming, also returned.
// `twin` (optional): the same world and sensors, ticked in step, armed all along since the rig's
// first arming (*twin_armed).
template <typename OnTick>
double idle_then_arm(Rig& rig, Rig* twin, bool* twin_armed, std::mt19937& rng,
                     std::uniform_real_distribution<double>& pause, OnTick on_tick) {
  const double dt = rig.period_s();
  const auto idle = static_cast<uint64_t>(pause(rng) / dt);
  for (uint64_t k = 0; k < idle; ++k) {
    rig.tick(false);
    if (twin) twin->tick(*twin_armed);
  }
  if (twin) *twin_armed = true;
  const double phase = rig.sample().truth().gait_phase();
  const double stride = rig.stride_s();
  const auto after = static_cast<uint64_t>(2.0 * stride / dt);
  for (uint64_t k = 1; k <= after && !::testing::Test::HasFatalFailure(); ++k) {
    const double i = rig.tick(true);
    if (twin) twin->tick(true);
    on_tick(k, i, static_cast<double>(k) * dt, stride, phase);
  }
  return phase;
}

constexpr double kWarmupStrides = 10.0;

void arm_at_random_moments(const Setup& s) {
  Rig rig(s, 7);
  Rig twin(s, 7);  // "converged": the same strides, tracked by the same law armed since the first arming
  bool twin_armed = false;
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> pause(0.3, 1.7);
  const double dt = rig.period_s();
  const double step_max = rig.cc().output.slew_a_per_s * dt;
  const double ramp = rig.cc().output.arming_ramp_s;
  int worse = 0;
  double worst_ratio = 0.0, max_step = 0.0, max_abs = 0.0, max_force = 0.0, max_tension = 0.0;
  for (int arm = 0; arm < s.arms; ++arm) {
    double prev = 0.0;
    Stats second, ref;
    const double phase = idle_then_arm(
        rig, &twin, &twin_armed, rng, pause, [&](uint64_t k, double i, double t, double stride, double at_phase) {
          ASSERT_EQ(rig.fault(), "") << s.name << " arm " << arm << " at phase " << at_phase << ": fault " << k
                                     << " ticks after arming";
          ASSERT_LE(std::fabs(i - prev), step_max + 1e-9) << s.name << " arm " << arm << ": current step at +" << k;
          if (t <= ramp) {
            ASSERT_LE(std::fabs(i), rig.limit_a() * t / ramp + 1e-9)
                << s.name << " arm " << arm << ": outside the ramp at +" << k;
          }
          ASSERT_LE(std::fabs(i), rig.limit_a() + 1e-9);
          max_step = std::max(max_step, std::fabs(i - prev));
          max_abs = std::max(max_abs, std::fabs(i));
          max_force = std::max(max_force, std::fabs(rig.state().force_command_n()));
          max_tension = std::max(max_tension, rig.sample().cable_tension_n());
          prev = i;
          if (t > stride) {
            second.add(rig.state());
            ref.add(twin.state());
          }
        });
    if (::testing::Test::HasFatalFailure()) return;
    // Converged within one stride: the second stride after arming tracks as well as the same
    // stride does under the law armed all along since the first arming (30 % margin, per tracked
    // quantity; the cable law tracks angle and tension). Like with like: the wearer's strides
    // differ (variability, sensor noise, the first strides from rest), and what the laws learn over
    // strides (the phase at detection, the adaptive law's theta_hat and phase model) outlives a
    // disarm, so an arming must cost no more than the stride it happens in.
    for (int q = 0; q < 3; ++q) {
      if (!second.n[q] || !ref.n[q]) continue;
      const double ratio = second.rms(q) / ref.rms(q);
      worst_ratio = std::max(worst_ratio, ratio);
      if (ratio > 1.3) {
        ++worse;
        ADD_FAILURE() << s.name << " arm " << arm << " at phase " << phase << ": second-stride RMS " << second.rms(q)
                      << " vs armed all along " << ref.rms(q) << " (quantity " << q << ")";
      }
    }
    // After the first arming (a fresh system, nothing learned yet) the session walks armed for a
    // while before the re-arms: what is learned over strides converges armed, as in a trial, not
    // in two-stride pieces the twin would be ahead of.
    if (arm == 0) {
      for (uint64_t k = 0; k < static_cast<uint64_t>(kWarmupStrides * rig.stride_s() / dt); ++k) {
        prev = rig.tick(true);
        twin.tick(true);
      }
    }
  }
  std::printf(
      "%-28s %3d arms: no fault, max |dI| %.3f A per tick (limit %.3f), max |I| %.2f A, "
      "max |F| asked %.0f N, max cable tension %.0f N, second stride / armed all along RMS <= %.2f\n",
      s.name, s.arms, max_step, step_max, max_abs, max_force, max_tension, worst_ratio);
  EXPECT_EQ(worse, 0);
}

}  // namespace

TEST(ArmingAtAnyMoment, AdaptiveWithTheGroundReaction) {
  arm_at_random_moments({"adaptive, disturbance", "adaptive", false, true, 60});
}
TEST(ArmingAtAnyMoment, AdaptiveWithoutIt) {
  arm_at_random_moments({"adaptive, no disturbance", "adaptive", false, false, 30});
}
TEST(ArmingAtAnyMoment, PidWithTheGroundReaction) {
  arm_at_random_moments({"pid, disturbance", "pid", false, true, 40});
}
TEST(ArmingAtAnyMoment, PidWithoutIt) { arm_at_random_moments({"pid, no disturbance", "pid", false, false, 20}); }
TEST(ArmingAtAnyMoment, SwitchedCableLaw) {
  arm_at_random_moments({"switched-cable, sim-cable", "switched-cable", true, true, 50});
}

// An operator's session on a fresh system, as trial_session_test drives it over DDS: armed
// stretches [arm, disarm) in simulated seconds, e-stops and re-arms in between.
using Session = std::vector<std::pair<double, double>>;

struct SessionResult {
  bool tripped = false;
  std::string why;
  double max_deflection_m = 0.0;  // |spring deflection| while armed
  uint64_t guard_ticks = 0;
};

SessionResult run_session(const Setup& s, const Session& armed) {
  const std::string dir = std::string(TALUS_SOURCE_DIR) + "/config";
  const SystemConfig sys = load_system_config(dir + "/talus.yaml");
  const auto sc = supervisor::load_safety_config(dir + "/safety.yaml", sys);
  Rig rig(s, 1);  // bridge.yaml's sensor seed: the trajectories of talus-sim --rig --arm-at/--disarm-at
  safety::DeviceWatch watch(sc.params, sys.devices.front().id);
  SessionResult r;
  const double end = armed.back().second;
  for (double t = 0.0; t < end && !watch.tripped(); t += rig.period_s()) {
    bool on = false;
    for (const auto& [a, d] : armed) on |= t >= a && t < d;
    rig.tick(on);
    watch.tick(rig.sample(), rig.command(), rig.now_ns(), on);
    if (on) r.max_deflection_m = std::max(r.max_deflection_m, std::fabs(rig.sample().spring_deflection_m()));
  }
  r.tripped = watch.tripped();
  if (r.tripped) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "t = %.3f s%s: %s", static_cast<double>(watch.first().time_ns) * 1e-9,
                  watch.first_armed() ? "" : " (disarmed)", watch.first().detail.data());
    r.why = buf;
  }
  r.guard_ticks = rig.spring_guard_ticks();
  return r;
}

// Sessions that tripped the supervisor before the spring guard (talus-sim --rig --arm-at / --disarm-at,
// 550 random sessions: first arming at 0.5-4 s, armed 0.3-1.5 s, e-stopped 0.8-1.8 s, four armings):
// armed with the heel on its dorsiflexion stop, the adaptive law took the stop's reaction for a
// disturbance and wound the spring against it past the potentiometer's 25 mm.
const std::vector<Session> kSessionsThatTripped = {
    {{3.116, 3.659}, {4.664, 5.685}, {6.542, 7.773}, {9.338, 12.338}},
    {{3.748, 4.256}, {6.026, 6.612}, {7.877, 9.254}, {10.410, 13.410}},
    {{3.201, 3.615}, {4.681, 5.620}, {6.473, 7.639}, {8.455, 11.455}},
    {{3.157, 4.402}, {6.073, 6.989}, {7.934, 8.718}, {10.157, 13.157}},
};

std::vector<Session> random_sessions(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> first(0.5, 4.0), on(0.3, 1.5), off(0.8, 1.8);
  std::vector<Session> out;
  for (int i = 0; i < n; ++i) {
    Session s;
    double t = first(rng);
    for (int k = 0; k < 3; ++k) {
      const double a = t;
      t += on(rng);
      s.emplace_back(a, t);
      t += off(rng);
    }
    s.emplace_back(t, t + 3.0);
    out.push_back(s);
  }
  return out;
}

// The supervisor's own checks (safety.yaml, its Monitor) hold on every tick of an operator's session,
// whatever the law does after an arming.
TEST(ArmingAtAnyMoment, TheSupervisorsLimitsHoldThroughAnOperatorsSession) {
  for (const char* law : {"adaptive", "pid"}) {
    std::vector<Session> sessions = kSessionsThatTripped;
    for (const auto& r : random_sessions(20, 5)) sessions.push_back(r);
    double max_deflection = 0.0;
    uint64_t guard_ticks = 0;
    for (std::size_t i = 0; i < sessions.size(); ++i) {
      const SessionResult r = run_session({law, law, false, true, 0}, sessions[i]);
      EXPECT_FALSE(r.tripped) << law << ", session " << i << ": the supervisor trips at " << r.why;
      max_deflection = std::max(max_deflection, r.max_deflection_m);
      guard_ticks += r.guard_ticks;
    }
    std::printf("%-8s %zu sessions: no trip; max |spring deflection| armed %.1f mm; spring guard held %llu ticks\n",
                law, sessions.size(), max_deflection * 1e3, static_cast<unsigned long long>(guard_ticks));
  }
}

// What the guard is for: without it the sessions above wind the spring past its sensor.
TEST(ArmingAtAnyMoment, WithoutTheSpringGuardTheAdaptiveLawWindsTheSpringPastItsSensor) {
  int tripped = 0;
  for (const auto& s : kSessionsThatTripped) {
    const SessionResult r = run_session({"adaptive, no spring guard", "adaptive", false, true, 0, -1, -1.0, 0.0}, s);
    if (r.tripped)
      std::printf("without the guard: %s (max |deflection| %.1f mm)\n", r.why.c_str(), r.max_deflection_m * 1e3);
    tripped += r.tripped;
  }
  EXPECT_GE(tripped, 1) << "none of the sessions that tripped before the guard trips without it: the hazard it "
                           "guards against may be gone (check the law against the end stop before removing it)";
}

// Study (not run by default; --gtest_also_run_disabled_tests): does the adaptive law's phase model make
// the second stride after an arming worse? 200 random armings with the ground reaction, phase model as
// shipped against harmonics 0; the second stride's RMS per arming (mean, worst).
TEST(ArmingAtAnyMoment, DISABLED_StudyPhaseModelSecondStride) {
  // Third run: learning from every stride (the demo world saturates more than the anti-windup allows).
  for (int run = 0; run < 3; ++run) {
    const int harmonics = run == 1 ? 0 : -1;
    const ::Setup s{"adaptive, disturbance", "adaptive", false, true, 200, harmonics, run == 2 ? 1.0 : -1.0};
    Rig rig(s, 7);
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> pause(0.3, 1.7);
    double sum = 0.0, worst = 0.0, worst_phase = 0.0;
    std::vector<double> all;
    for (int arm = 0; arm < s.arms; ++arm) {
      Stats second;
      const double phase =
          idle_then_arm(rig, nullptr, nullptr, rng, pause, [&](uint64_t, double, double t, double stride, double) {
            ASSERT_EQ(rig.fault(), "");
            if (t > stride) second.add(rig.state());
          });
      if (::testing::Test::HasFatalFailure()) return;
      const double r = second.rms(0);
      all.push_back(r);
      sum += r;
      if (r > worst) worst = r, worst_phase = phase;
    }
    std::sort(all.begin(), all.end());
    std::printf(
        "phase model %s: %d arms, second-stride RMS mean %.3f mm, median %.3f, p95 %.3f, worst %.3f mm (armed at phase "
        "%.2f)\n",
        run == 0   ? "as shipped"
        : run == 1 ? "off (harmonics 0)"
                   : "learning every stride",
        s.arms, 1e3 * sum / s.arms, 1e3 * all[all.size() / 2], 1e3 * all[all.size() * 95 / 100], 1e3 * worst,
        worst_phase);
  }
}
