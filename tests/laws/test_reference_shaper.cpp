// Reference shaping (talus_laws reference_shaper.hpp): limits from the actuator's parameters,
// a feasible reference passes, an infeasible one is held within the limits, the gait preview.
#include <gtest/gtest.h>

#include <cmath>

#include "talus/gait/ankle_reference.hpp"
#include "talus/laws/gait_reference.hpp"
#include "talus/laws/reference_shaper.hpp"

using namespace talus::laws;

namespace {
ActuatorEnvelope re40() {  // the numbers of config/plant/sim-sea.yaml and controller.yaml
  ActuatorEnvelope a;
  a.bus_voltage_v = 24.0;
  a.terminal_resistance_ohm = 0.317;
  a.torque_constant_nm_per_a = 0.0302;
  a.lead_m = 0.002;
  a.efficiency = 0.9;
  a.current_limit_a = 5.0;
  a.moving_mass_kg = 168.1;
  return a;
}
constexpr double kPi = 3.141592653589793;
}  // namespace

TEST(ReferenceShaper, LimitsAreBackEmfSpeedAndForceOverMass) {
  const auto l = reference_shaper_limits(re40());
  // U = R I + kt w  ->  w = (24 - 0.317 * 5) / 0.0302 = 742.2 rad/s; nut: w * 2 mm / 2 pi.
  EXPECT_NEAR(l.speed_mps, (24.0 - 0.317 * 5.0) / 0.0302 * 0.002 / (2 * kPi), 1e-12);
  EXPECT_NEAR(l.speed_mps, 0.2363, 1e-4);
  // eq. 3.1: F = 2 pi eta kt I / lead = 427 N.
  EXPECT_NEAR(l.force_n, 2 * kPi * 0.9 * 0.0302 * 5.0 / 0.002, 1e-9);
  EXPECT_NEAR(l.accel_mps2, l.force_n / 168.1, 1e-12);
  ReferenceShaperParams p;
  p.actuator = re40();
  p.force_margin = 0.5;
  p.speed_margin = 0.8;
  EXPECT_NEAR(p.max_accel_mps2(), 0.5 * l.accel_mps2, 1e-12);
  // Half the current for accelerating leaves more voltage for speed.
  EXPECT_NEAR(p.max_speed_mps(), 0.8 * (24.0 - 0.317 * 2.5) / 0.0302 * 0.002 / (2 * kPi), 1e-12);
  EXPECT_FALSE(ActuatorEnvelope{}.complete());  // nothing typed in: zero until config fills it
  EXPECT_TRUE(re40().complete());
}

TEST(ReferenceShaper, FeasibleReferencePassesWithThePreviewCancellingTheDelay) {
  // A slow sine (2 mm, 1 Hz: 12.6 mm/s, 79 mm/s^2, far inside the limits), previewed by 2 / w_f.
  ReferenceShaperParams p;
  p.actuator = re40();
  ReferenceShaperState s;
  const double A = 0.002, w = 2 * kPi, dt = 1e-3, tau = p.preview();
  EXPECT_NEAR(tau, 2.0 / p.smoothing_radps, 1e-15);
  double worst = 0.0, worst_no_preview = 0.0;
  ReferenceShaperState s0;
  ReferenceShaperParams p0 = p;
  p0.preview_s = 0.0;
  for (int i = 0; i < 4000; ++i) {
    const double t = i * dt;
    auto r = [&](double tt) {
      return HeelReference{A * std::sin(w * tt), A * w * std::cos(w * tt), -A * w * w * std::sin(w * tt),
                           -A * w * w * w * std::cos(w * tt), A * w * w * w * w * std::sin(w * tt)};
    };
    const auto o = reference_shaper_step(p, s, r(t + tau), dt);
    const auto o0 = reference_shaper_step(p0, s0, r(t), dt);
    EXPECT_FALSE(s.limited);
    if (t > 1.0) {
      worst = std::max(worst, std::abs(o.z_m - r(t).z_m));
      worst_no_preview = std::max(worst_no_preview, std::abs(o0.z_m - r(t).z_m));
    }
  }
  EXPECT_LT(worst, 0.01 * A);              // within 1 % of the amplitude
  EXPECT_GT(worst_no_preview, 5 * worst);  // the low-pass delay (25 ms = 0.16 rad) without it
}

TEST(ReferenceShaper, InfeasibleStepIsFollowedWithinSpeedAndAcceleration) {
  ReferenceShaperParams p;
  p.actuator = re40();
  p.force_margin = 0.5;
  p.speed_margin = 0.8;
  ReferenceShaperState s;
  const double dt = 1e-3, vmax = p.max_speed_mps(), amax = p.max_accel_mps2();
  double max_v = 0.0, max_a = 0.0, z = 0.0;
  bool limited = false;
  for (int i = 0; i < 3000; ++i) {
    const HeelReference r{i * dt >= 0.1 ? 0.03 : 0.0, 0, 0, 0, 0};  // 30 mm step at 0.1 s
    const auto o = reference_shaper_step(p, s, r, dt);
    limited = limited || s.limited;
    max_v = std::max(max_v, std::abs(o.dz_mps));
    max_a = std::max(max_a, std::abs(o.d2z_mps2));
    EXPECT_TRUE(std::isfinite(o.d3z_mps3) && std::isfinite(o.d4z_mps4));
    z = o.z_m;
  }
  EXPECT_TRUE(limited);
  EXPECT_LE(max_v, vmax * (1 + 1e-9));
  EXPECT_LE(max_a, amax * 1.02);  // the low-pass of a bounded-acceleration signal (+ Euler)
  EXPECT_GT(max_v, 0.9 * vmax);   // and it used what the actuator has
  EXPECT_NEAR(z, 0.03, 1e-5);     // settled on the step
}

TEST(ReferenceShaper, DerivativesAreThoseOfTheOutput) {
  // d/dt of each output equals the next output derivative (finite differences).
  ReferenceShaperParams p;
  p.actuator = re40();
  ReferenceShaperState s;
  const double dt = 1e-4;
  HeelReference prev{};
  double worst_rel = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double t = i * dt;
    const auto g = talus::gait::heel_reference(std::fmod(t / 1.0, 1.0), 1.0, 0.086);
    const auto o = reference_shaper_step(p, s, g, dt);
    if (i > 1000) {
      worst_rel = std::max(worst_rel, std::abs((o.z_m - prev.z_m) / dt - 0.5 * (o.dz_mps + prev.dz_mps)));
      worst_rel =
          std::max(worst_rel, std::abs((o.dz_mps - prev.dz_mps) / dt - 0.5 * (o.d2z_mps2 + prev.d2z_mps2)) / 10);
    }
    prev = o;
  }
  EXPECT_LT(worst_rel, 2e-3);
}

TEST(GaitReference, PreviewIsTheReferenceThatFollowsWithoutANewStrike) {
  GaitReferenceParams p;
  GaitReferenceState s;
  gait_reference_reset(p, s);
  const double dt = 1e-3;
  // Two strikes 1 s apart, then look 50 ms ahead and step there.
  for (int i = 0; i <= 1300; ++i) {
    const double t = i * dt;
    const double ph = std::fmod(t, 1.0);
    gait_reference_step(p, s, t, ph < 0.3 ? 1.0 : 0.0);
  }
  GaitReferenceState copy = s;
  const HeelReference ahead = gait_reference_at(p, s, 1.35);
  for (int i = 1301; i <= 1350; ++i) gait_reference_step(p, copy, i * dt, 0.0);
  const auto now = gait_reference_step(p, copy, 1.35, 0.0);
  EXPECT_NEAR(ahead.z_m, now.ref.z_m, 1e-12);
  EXPECT_NEAR(ahead.dz_mps, now.ref.dz_mps, 1e-12);
}
