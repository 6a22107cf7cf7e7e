#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "talus/gait/foot_load.hpp"
#include "talus/gait/gait_clock.hpp"
#include "talus/laws/gait_reference.hpp"

using namespace talus::laws;
namespace tg = talus::gait;

TEST(HeelStrike, DebounceRejectsSpikes) {
  HeelStrikeParams p;  // 10 ms debounce
  HeelStrikeState s;
  const double dt = 1e-3;
  int strikes = 0;
  for (int i = 0; i < 1000; ++i) {
    const double t = i * dt;
    const double load = (i >= 100 && i < 105) ? 1.0 : 0.0;  // 5 ms spike
    strikes += heel_strike_step(p, s, t, load).detected;
  }
  EXPECT_EQ(strikes, 0);
}

TEST(HeelStrike, ChatterGivesOneStrikeBackDated) {
  HeelStrikeParams p;
  HeelStrikeState s;
  const double dt = 1e-3;
  int strikes = 0;
  double when = -1;
  for (int i = 0; i < 2000; ++i) {
    const double t = i * dt;
    double load = 0.0;
    if (i >= 200 && i < 600) load = 0.8;
    if (i >= 200 && i < 230 && (i / 3) % 2) load = 0.2;  // chatter around the edge (below on-threshold)
    if (i >= 580 && i < 600 && (i / 2) % 2) load = 0.1;  // chatter at release
    const auto ev = heel_strike_step(p, s, t, load);
    if (ev.detected) {
      ++strikes;
      when = ev.time_s;
    }
  }
  EXPECT_EQ(strikes, 1);
  EXPECT_GE(when, 0.2);
  EXPECT_LE(when, 0.232);
}

TEST(StrideEstimator, ConvergesWithinTwoStridesAfterChange) {
  GaitReferenceParams p;
  GaitReferenceState s;
  gait_reference_reset(p, s);
  // Treadmill: 6 strides at 1.0 s, then 0.8 s (0.6 -> ... Hz change), arch FSR as the sensor.
  tg::StrideSchedule sched{{1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.8}, false};
  tg::GaitClock clk(sched);
  const double dt = 1e-3;
  std::int64_t strikes_after_change = -1;
  double max_err_after_two = 0.0;
  for (int i = 0; i < 12000; ++i) {
    const double t = clk.time_s();
    const auto out = gait_reference_step(p, s, t, tg::foot_loads(clk.phase()).arch);
    if (clk.stride_index() >= 6 && out.heel_strike) ++strikes_after_change;
    if (strikes_after_change >= 2) max_err_after_two = std::max(max_err_after_two, std::abs(out.period_s - 0.8));
    if (i == 5500) {
      EXPECT_NEAR(out.period_s, 1.0, 2e-3);
    }
    clk.advance(dt);
  }
  EXPECT_GE(strikes_after_change, 5);
  EXPECT_LT(max_err_after_two, 0.8 * 0.01);  // within 1 % from the second strike after the change
}

TEST(GaitReference, PhaseFollowsTimeSinceStrike) {
  GaitReferenceParams p;
  GaitReferenceState s;
  gait_reference_reset(p, s);
  const double dt = 1e-3;
  // Before any strike: hold position, zero derivatives.
  auto out = gait_reference_step(p, s, 0.0, 0.0);
  EXPECT_FALSE(out.started);
  EXPECT_EQ(out.ref.dz_mps, 0.0);
  // Square-wave sensor with period 0.9 s, contact for 0.5 s.
  double phase_at_half = -1;
  for (int i = 0; i < 5000; ++i) {
    const double t = i * dt;
    const double load = std::fmod(t, 0.9) < 0.5 ? 1.0 : 0.0;
    out = gait_reference_step(p, s, t, load);
    if (i == 2 * 900 + 450) phase_at_half = out.phase;  // 3rd stride, mid way
  }
  EXPECT_NEAR(out.period_s, 0.9, 1.5e-3);  // sampled at 1 ms
  EXPECT_NEAR(phase_at_half, 0.5, 2e-3);
  // Derivatives are time derivatives for the estimated period.
  const auto r = tg::heel_reference(out.phase, out.period_s);
  EXPECT_NEAR(out.ref.dz_mps, r.dz_mps, 1e-12);
}

TEST(GaitReference, LateStrikeHolds) {
  GaitReferenceParams p;
  GaitReferenceState s;
  gait_reference_reset(p, s);
  GaitReferenceOutput out;
  for (int i = 0; i < 3000; ++i) {
    const double t = i * 1e-3;
    out = gait_reference_step(p, s, t, t < 0.3 ? 1.0 : 0.0);  // one strike, then nothing
  }
  EXPECT_TRUE(out.started);
  EXPECT_DOUBLE_EQ(out.phase, 1.0);
  EXPECT_EQ(out.ref.dz_mps, 0.0);
  EXPECT_NEAR(out.ref.z_m, tg::heel_reference(0.0, 1.0).z_m, 1e-12);
}

TEST(Smoothstep9, DerivativesMatchFiniteDifferences) {
  const double h = 1e-6;
  for (double t = 0.05; t < 1.0; t += 0.07) {
    double a[5], up[5], dn[5];
    smoothstep9(t, a);
    smoothstep9(t + h, up);
    smoothstep9(t - h, dn);
    for (int k = 1; k < 5; ++k) EXPECT_NEAR(a[k], (up[k - 1] - dn[k - 1]) / (2 * h), 1e-4 * (1 + std::abs(a[k])));
  }
  double e[5];
  smoothstep9(1.0, e);
  EXPECT_EQ(e[0], 1.0);
  smoothstep9(0.0, e);
  EXPECT_EQ(e[0], 0.0);
}

TEST(BlendReferences, LeibnizDerivativesAreTimeDerivatives) {
  // Blend two different periodic references; the blended derivatives must differentiate the blend.
  const double t0 = 0.2, T = 0.05, h = 1e-6;
  auto f = [&](double t) {
    return blend_references(tg::heel_reference(std::fmod(t, 1.0), 1.0),
                            tg::heel_reference(std::fmod(t / 0.8, 1.0), 0.8), t, t0, T);
  };
  for (double t = t0 + 0.003; t < t0 + T; t += 0.0041) {
    const auto c = f(t), u = f(t + h), d = f(t - h);
    EXPECT_NEAR(c.dz_mps, (u.z_m - d.z_m) / (2 * h), 1e-6);
    EXPECT_NEAR(c.d2z_mps2, (u.dz_mps - d.dz_mps) / (2 * h), 1e-4);
    EXPECT_NEAR(c.d3z_mps3, (u.d2z_mps2 - d.d2z_mps2) / (2 * h), 1e-2);
    EXPECT_NEAR(c.d4z_mps4, (u.d3z_mps3 - d.d3z_mps3) / (2 * h), 1.0);
  }
}

TEST(GaitReference, BlendKeepsReferenceContinuousAcrossPeriodChange) {
  // Guess 1.0 s, sensor says 0.6 s; first strike from the hold. A continuous signal's largest
  // tick-to-tick change shrinks with the tick; a jump does not. Check up to the 4th derivative.
  auto max_steps = [](double blend, double dt) {
    GaitReferenceParams p;
    p.blend_s = blend;
    GaitReferenceState s;
    gait_reference_reset(p, s);
    HeelReference prev{};
    std::array<double, 5> m{};
    for (int i = 0; i < static_cast<int>(2.5 / dt); ++i) {
      const double t = i * dt;
      const auto out = gait_reference_step(p, s, t, std::fmod(t, 0.6) < 0.3 ? 1.0 : 0.0);
      if (i > 0) {
        const double d[5] = {out.ref.z_m - prev.z_m, out.ref.dz_mps - prev.dz_mps, out.ref.d2z_mps2 - prev.d2z_mps2,
                             out.ref.d3z_mps3 - prev.d3z_mps3, out.ref.d4z_mps4 - prev.d4z_mps4};
        for (int k = 0; k < 5; ++k) m[k] = std::max(m[k], std::abs(d[k]));
      }
      prev = out.ref;
    }
    return m;
  };
  const auto coarse = max_steps(0.05, 1e-4), fine = max_steps(0.05, 1e-5);
  for (int k = 0; k < 5; ++k) EXPECT_LT(fine[k], 0.2 * coarse[k]) << "derivative " << k;
  const auto coarse0 = max_steps(0.0, 1e-4), fine0 = max_steps(0.0, 1e-5);
  EXPECT_GT(fine0[4], 0.5 * coarse0[4]);  // without the blend the 4th derivative jumps
  EXPECT_GT(fine0[1], 0.5 * coarse0[1]);  // ... and so does the velocity (hold -> moving)
}

TEST(GaitReference, SwitchDuringBlendStaysContinuous) {
  // Three strikes within one 50 ms blend (forced with min_stride_s = 0): the nested blends keep
  // the reference continuous. (The 20 ms intervals are rejected by the stride estimator.)
  GaitReferenceParams p;
  p.strike.min_stride_s = 0.0;
  p.strike.debounce_s = 0.0;
  GaitReferenceState s;
  gait_reference_reset(p, s);
  const double dt = 1e-5;
  HeelReference prev{};
  double max_dz = 0;
  for (int i = 0; i < 20000; ++i) {
    const double t = i * dt;
    const bool on = (t > 0.01 && t < 0.02) || (t > 0.03 && t < 0.04) || t > 0.05;  // 3 strikes in 40 ms
    const auto out = gait_reference_step(p, s, t, on ? 1.0 : 0.0);
    if (i > 0) max_dz = std::max(max_dz, std::abs(out.ref.dz_mps - prev.dz_mps));
    prev = out.ref;
  }
  EXPECT_LT(max_dz, 1e-3);  // m/s per 10 us tick
}

namespace {
// A wearer walking their own gait z_u at a constant period; the arch sensor fires `fires_at` into
// each stride. `held` of the way from z_u to the reference is where the orthosis keeps the heel,
// and the series spring carries the wearer's pull as a deflection (K_w = k: z_t - z_h = -(z_u - z_h)).
struct CalibrationRun {
  double offset = 0.0;
  std::int64_t updates = 0;
  double last_rms_m = 0.0;  // z_u - r over the last stride
};

CalibrationRun walk(const GaitReferenceParams& p, double fires_at, double held, int strides, bool usable = true,
                    double wearer_lead = 0.0, double undriven_after_fire = 0.0) {
  GaitReferenceState s;
  gait_reference_reset(p, s);
  const double T = 1.2, dt = 1e-3;
  const long n = static_cast<long>(strides * T / dt);
  double se = 0.0;
  long ne = 0;
  for (long i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt;
    const double wearer_phase = std::fmod(t / T, 1.0);
    const double since_fire = std::fmod(wearer_phase - fires_at + 1.0, 1.0);
    const auto out = gait_reference_step(p, s, t, since_fire < 0.4 ? 1.0 : 0.0);
    const double z_u = tg::heel_reference(std::fmod(wearer_phase + wearer_lead, 1.0), T).z_m;
    const double z_h = z_u + held * (out.ref.z_m - z_u);
    const bool driving = since_fire >= undriven_after_fire;
    gait_phase_calibration_observe(p, s, z_h - out.ref.z_m, -(z_u - z_h), out.ref.dz_mps, driving, !usable);
    if (t >= (strides - 1) * T) {
      se += (z_u - out.ref.z_m) * (z_u - out.ref.z_m);
      ++ne;
    }
  }
  return {s.phase_offset, s.calibration_updates, std::sqrt(se / static_cast<double>(ne))};
}

GaitReferenceParams calibrating() {
  GaitReferenceParams p;
  p.stride.initial_period_s = 1.2;
  p.calibration.enabled = true;
  p.calibration.rate = 0.5;
  return p;
}
}  // namespace

TEST(PhaseCalibration, LearnsWhereTheSensorFiresWhateverTheOrthosisDoes) {
  // The sensor fires 6 % into the wearer's stride. Whether the orthosis lets the heel go with the
  // wearer (held 0) or keeps it 80 % of the way on the late reference (the spring then carries the
  // pull), the learned phase lands on 0.06 and the reference on the wearer's gait.
  const GaitReferenceParams p = calibrating();
  for (double held : {0.0, 0.8}) {
    const CalibrationRun r = walk(p, 0.06, held, 20);
    std::printf("held %.1f: learned %.4f after %lld updates, |z_u - r| %.3f mm RMS\n", held, r.offset,
                static_cast<long long>(r.updates), r.last_rms_m * 1e3);
    EXPECT_NEAR(r.offset, 0.06, 0.003) << held;
    EXPECT_GE(r.updates, 15);
    EXPECT_LT(r.last_rms_m, 0.4e-3) << held;
  }
  GaitReferenceParams off = p;
  off.calibration.enabled = false;
  const CalibrationRun r = walk(off, 0.06, 0.0, 20);
  EXPECT_EQ(r.offset, 0.0);
  EXPECT_GT(r.last_rms_m, 3e-3);  // uncalibrated, the reference runs 6 % behind the wearer
}

TEST(PhaseCalibration, StaysInItsBoundsAndLearnsNothingFromSaturatedTicks) {
  GaitReferenceParams p = calibrating();
  // The sensor fires 6 % into the stride, the bound is 3 %: the learned phase stops there.
  p.calibration.max_phase = 0.03;
  EXPECT_EQ(walk(p, 0.06, 0.0, 20).offset, 0.03);
  // A wearer 4 % behind the sensor's timing: at min_phase (the sensor cannot fire before the strike).
  EXPECT_EQ(walk(p, 0.0, 0.0, 20, true, -0.04).offset, p.calibration.min_phase);
  // Every tick saturated: nothing learned, the configured phase at detection stays.
  p.phase_at_detection = 0.02;
  const CalibrationRun r = walk(p, 0.06, 0.0, 20, false);
  EXPECT_EQ(r.offset, 0.02);
  EXPECT_EQ(r.updates, 0);
}

TEST(PhaseCalibration, LearnsNothingFromAStrideNotDrivenThroughout) {
  // Armed (or past the law's start-up blend) 5 % into every stride: 95 % of the ticks would be
  // usable, but the heel did not follow the reference for the whole stride, so nothing is learned.
  GaitReferenceParams p = calibrating();
  p.phase_at_detection = 0.02;
  const CalibrationRun r = walk(p, 0.06, 0.0, 20, true, 0.0, 0.05);
  EXPECT_EQ(r.updates, 0);
  EXPECT_EQ(r.offset, 0.02);
  EXPECT_NEAR(walk(p, 0.06, 0.0, 20).offset, 0.06, 0.003);  // driven throughout, the same walk learns
}

TEST(PhaseCalibration, OffLeavesTheReferenceAsItWas) {
  // Disabled, observing changes nothing: the reference is the same, to the bit, with or without it.
  GaitReferenceParams p;
  p.phase_at_detection = 0.04;
  GaitReferenceState a, b;
  gait_reference_reset(p, a);
  gait_reference_reset(p, b);
  for (int i = 0; i < 6000; ++i) {
    const double t = i * 1e-3, load = std::fmod(t, 1.1) < 0.4 ? 1.0 : 0.0;
    const auto oa = gait_reference_step(p, a, t, load);
    const auto ob = gait_reference_step(p, b, t, load);
    gait_phase_calibration_observe(p, b, 0.01, 0.002, oa.ref.dz_mps, true, false);
    ASSERT_EQ(oa.ref.z_m, ob.ref.z_m) << i;
    ASSERT_EQ(oa.ref.d4z_mps4, ob.ref.d4z_mps4) << i;
    ASSERT_EQ(oa.phase, ob.phase) << i;
  }
  EXPECT_EQ(b.phase_offset, 0.04);
}
