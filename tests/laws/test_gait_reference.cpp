#include <gtest/gtest.h>

#include <array>
#include <cmath>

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
