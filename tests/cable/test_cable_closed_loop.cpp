// Closed loop: talus_cable_law on talus_cable_plant with the virtual human walking (talus_gait).
// Numbers printed with "[ measured ]" are quoted in docs/controllers-cable.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "alloc_counter.hpp"
#include "talus/cable_law/gain_conditions.hpp"
#include "talus/cable_law/switched_cable_law.hpp"
#include "talus/cable_plant/ankle_model.hpp"
#include "talus/cable_plant/healthy_gait.hpp"

using namespace talus;
using cable_law::SubLaw;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kWarmup_s = 2.5;  // two strides to learn the stride period and toe landmark

struct Metrics {
  int strides = 0;
  // sigma_m (early stance)
  long tens_samples = 0;        // after the transient
  double tens_rel_err_max = 0;  // max |T - T_d| / T_d
  double tens_rel_err_rms = 0;
  long tens_slack_ticks = 0;  // while sigma_m is active (whole window)
  long tens_ticks = 0;
  // sigma_p (mid-late stance)
  long pert_ticks = 0;
  double pert_rms_rad = 0, pert_bump_rms_rad = 0, pert_max_rad = 0;
  double min_peak_perturbation_rad = 1e9;  // per stride: max (q - q_h) during the bump
  long guard_ticks = 0;
  // swing / neither
  long swing_ticks = 0, swing_slack_ticks = 0;
  double swing_tension_max = 0, swing_current_max = 0, swing_dev_max_rad = 0;
  // whole run
  long slack_ticks = 0, sat_ticks = 0, ticks = 0;
  double current_max = 0, tension_max = 0;
  double nd_max = 0;         // max |N_d| (eq. 11) along the perturbation windows
  double chi_ratio_max = 0;  // max |chi_m| / (rho1 + rho2 |psi_m|) (eq. 22) along sigma_m
  bool fault = false, finite = true;
};

Metrics run(const cable_plant::CablePlantParams& pp, const cable_law::SwitchedCableParams& cp, double seconds,
            std::uint64_t seed) {
  cable_plant::HealthyGaitParams gp;
  cable_plant::CableRig rig(pp, gp, seed);
  cable_law::SwitchedCableLaw law(cp);
  Metrics m;
  double se2 = 0, sb2 = 0, st2 = 0;
  long nb = 0;
  double stride_peak = -1e9;
  bool in_bump = false;
  const int n = static_cast<int>(seconds / pp.tick_s);
  const double jm = pp.motor.rotor_inertia_kgm2 + pp.motor.gear_inertia_kgm2;
  for (int k = 0; k < n; ++k) {
    const auto& meas = rig.plant().measurement();
    const cable_law::CableLawInput in{
        meas.hw_time_ns * 1e-9,    meas.ankle_angle_rad, meas.ankle_velocity_radps, meas.motor_angle_rad,
        meas.motor_velocity_radps, meas.cable_tension_n, meas.heel_fsr_v,           meas.toe_fsr_v};
    const auto out = law.step(in);
    const auto& s = law.state();
    rig.step({out.motor_current_a});
    const auto& tr = rig.plant().truth();
    m.finite = m.finite && std::isfinite(tr.ankle_angle_rad) && std::isfinite(out.motor_current_a);
    m.fault = m.fault || out.fault;
    m.current_max = std::max(m.current_max, std::abs(out.motor_current_a));
    if (tr.time_s < kWarmup_s) continue;
    ++m.ticks;
    m.slack_ticks += tr.cable_slack;
    m.sat_ticks += out.saturated;
    m.tension_max = std::max(m.tension_max, tr.cable_tension_n);
    const bool bump_now = s.active == SubLaw::Perturbation && std::abs(s.perturbation.bump_rad) > 1e-4 &&
                          tr.time_s - s.perturbation.onset_time_s > cp.perturbation.onset_blend_s;
    // One perturbation window per stride; only windows that start after the warm-up count.
    const bool in_p = s.active == SubLaw::Perturbation && s.perturbation.onset_time_s >= kWarmup_s;
    if (in_p && !in_bump) stride_peak = -1e9;
    if (!in_p && in_bump) {
      m.min_peak_perturbation_rad = std::min(m.min_peak_perturbation_rad, stride_peak);
      ++m.strides;
    }
    in_bump = in_p;
    switch (s.active) {
      case SubLaw::Tensioning: {
        ++m.tens_ticks;
        m.tens_slack_ticks += tr.cable_slack;
        const auto& ts = s.tensioning;
        if (tr.time_s - ts.onset_time_s > cp.tensioning.tension_ramp_s + 0.03) {
          const double rel = std::abs(tr.cable_tension_n - ts.tension_desired_n) / cp.tensioning.desired_tension_n;
          m.tens_rel_err_max = std::max(m.tens_rel_err_max, rel);
          st2 += rel * rel;
          ++m.tens_samples;
        }
        // Eq. 21 along the trajectory (d_m from the true motor torque balance, eq. 3).
        const double am = cp.tensioning.alpha_m_per_s;
        const double chi = jm * (ts.admittance.accel_radps2 + am * ts.terms.nu_radps - am * am * ts.terms.eta_rad) +
                           pp.motor.torque_constant_nm_per_a * tr.motor_current_a - jm * tr.motor_accel_radps2 +
                           ts.terms.eta_rad;
        m.chi_ratio_max =
            std::max(m.chi_ratio_max, std::abs(chi) / (cp.tensioning.rho1 + cp.tensioning.rho2 * ts.terms.psi_norm));
        break;
      }
      case SubLaw::Perturbation: {
        ++m.pert_ticks;
        m.guard_ticks += s.perturbation.guard_active;
        const auto& d = s.perturbation.desired;
        const double e = d.q_rad - tr.ankle_angle_rad;
        se2 += e * e;
        m.pert_max_rad = std::max(m.pert_max_rad, std::abs(e));
        if (bump_now) {
          sb2 += e * e;
          ++nb;
          stride_peak = std::max(stride_peak, tr.ankle_angle_rad - tr.healthy_angle_rad);
        }
        // Eq. 11 with d = d_ext - tau_human (the human is the paper's unmodelled musculoskeletal term).
        const auto& a = pp.ankle;
        const double nd = -tr.human_torque_nm + tr.disturbance_nm + a.inertia_kgm2 * d.qdd_radps2 +
                          cable_plant::passive_moment_nm(a, d.q_rad, d.qd_radps) +
                          cable_plant::gravity_moment_nm(a, d.q_rad);
        m.nd_max = std::max(m.nd_max, std::abs(nd));
        break;
      }
      default:
        ++m.swing_ticks;
        m.swing_slack_ticks += tr.cable_slack;
        m.swing_tension_max = std::max(m.swing_tension_max, tr.cable_tension_n);
        m.swing_current_max = std::max(m.swing_current_max, std::abs(out.motor_current_a));
        if (tr.heel_load + tr.toe_load == 0.0)  // true swing (foot off the ground)
          m.swing_dev_max_rad = std::max(m.swing_dev_max_rad, std::abs(tr.ankle_angle_rad - tr.healthy_angle_rad));
        break;
    }
  }
  m.pert_rms_rad = std::sqrt(se2 / std::max(1L, m.pert_ticks));
  m.pert_bump_rms_rad = std::sqrt(sb2 / std::max(1L, nb));
  m.tens_rel_err_rms = std::sqrt(st2 / std::max(1L, m.tens_samples));
  return m;
}

void print(const char* name, const Metrics& m) {
  std::printf(
      "[ measured ] %s: %d strides | early stance: |T-T_d|/T_d max %.3f rms %.3f, slack %ld/%ld ticks | "
      "mid-late stance: e rms %.3f deg (bump %.3f deg), max %.3f deg, min peak perturbation %.2f deg, guard %.1f %% | "
      "swing: T max %.1f N, |i| max %.2f A, slack %ld/%ld, max |q-q_h| %.2f deg | run: T max %.1f N, |i| max %.2f A, "
      "saturated %ld, slack %ld/%ld | max|N_d| %.2f N m, max chi_m/(rho1+rho2|psi|) %.2f\n",
      name, m.strides, m.tens_rel_err_max, m.tens_rel_err_rms, m.tens_slack_ticks, m.tens_ticks, m.pert_rms_rad / kDeg,
      m.pert_bump_rms_rad / kDeg, m.pert_max_rad / kDeg, m.min_peak_perturbation_rad / kDeg,
      100.0 * m.guard_ticks / std::max(1L, m.pert_ticks), m.swing_tension_max, m.swing_current_max, m.swing_slack_ticks,
      m.swing_ticks, m.swing_dev_max_rad / kDeg, m.tension_max, m.current_max, m.sat_ticks, m.slack_ticks, m.ticks,
      m.nd_max, m.chi_ratio_max);
}

}  // namespace

TEST(CableClosedLoop, DefaultLawOnDefaultPlant) {
  const cable_plant::CablePlantParams pp;
  const cable_law::SwitchedCableParams cp;
  const auto check = cable_law::check_gain_conditions(cp);
  ASSERT_TRUE(check.ok) << check.message;

  const Metrics m = run(pp, cp, 14.0, 2024);
  print("default", m);
  ASSERT_TRUE(m.finite);
  ASSERT_FALSE(m.fault);
  EXPECT_GE(m.strides, 9);
  // Early stance: tension within +-20 % of T_d after the transient, never slack.
  EXPECT_GT(m.tens_samples, 300);
  EXPECT_LE(m.tens_rel_err_max, 0.20);
  EXPECT_EQ(m.tens_slack_ticks, 0);
  // Mid-late stance: the perturbation is tracked and really perturbs the ankle.
  EXPECT_LT(m.pert_rms_rad, 1.5 * kDeg);
  EXPECT_GT(m.min_peak_perturbation_rad, 0.6 * cp.perturbation.bump_amplitude_rad);
  // Swing: low tension, capped current, no slack, foot nearly free.
  EXPECT_LT(m.swing_tension_max, 30.0);
  EXPECT_LE(m.swing_current_max, cp.swing.current_limit_a + 1e-12);
  EXPECT_LE(m.swing_slack_ticks, m.swing_ticks / 200);
  EXPECT_LT(m.swing_dev_max_rad, 5.0 * kDeg);
  // Output limits.
  EXPECT_LE(m.current_max, cp.actuator.current_limit_a + 1e-12);
  // Theorem 1's declared bound holds along the simulated trajectories.
  EXPECT_LE(m.nd_max, cp.perturbation.xi_d_nm);
}

TEST(CableClosedLoop, OtherSeedsAndNoDisturbanceRegression) {
  const cable_plant::CablePlantParams pp;
  const cable_law::SwitchedCableParams cp;
  for (std::uint64_t seed : {7ull, 99ull}) {
    const Metrics m = run(pp, cp, 10.0, seed);
    char name[32];
    std::snprintf(name, sizeof name, "seed %llu", static_cast<unsigned long long>(seed));
    print(name, m);
    EXPECT_LE(m.tens_rel_err_max, 0.20) << name;
    EXPECT_EQ(m.tens_slack_ticks, 0) << name;
    EXPECT_LT(m.pert_rms_rad, 1.5 * kDeg) << name;
  }
}

TEST(CableClosedLoop, PaperPureVariantsForComparison) {
  // The Talus deviations switched off one at a time (reported in docs/controllers-cable.md).
  const cable_plant::CablePlantParams pp;
  {
    cable_law::SwitchedCableParams cp;
    cp.tensioning.ankle_feedforward = false;  // eq. 19 theta_d alone, anchored at activation
    const Metrics m = run(pp, cp, 10.0, 2024);
    print("no ankle feedforward in theta_d", m);
    EXPECT_GT(m.tens_rel_err_max, 0.20);  // the admittance alone cannot keep up with the ankle
  }
  {
    cable_law::SwitchedCableParams cp;
    cp.perturbation.floor_at_pretension = false;
    cp.perturbation.slack_guard_n = 0.0;  // eq. 15 output used as is
    const Metrics m = run(pp, cp, 10.0, 2024);
    print("eq. 15 without pretension floor/guard", m);
    EXPECT_GT(m.slack_ticks, 0);  // the cable goes slack in mid-late stance
  }
  {
    cable_law::SwitchedCableParams cp;
    cp.phase.rescale_at_toe_load = false;
    const Metrics m = run(pp, cp, 10.0, 2024);
    print("phase from heel strikes only", m);
  }
}

TEST(CableClosedLoop, LoopDoesNotAllocate) {
  const cable_plant::CablePlantParams pp;
  cable_plant::CableRig rig(pp, cable_plant::HealthyGaitParams{}, 1);
  cable_law::SwitchedCableLaw law{cable_law::SwitchedCableParams{}};
  talus::test::alloc_count_begin();
  for (int k = 0; k < 3000; ++k) {
    const auto& meas = rig.plant().measurement();
    const auto out =
        law.step({meas.hw_time_ns * 1e-9, meas.ankle_angle_rad, meas.ankle_velocity_radps, meas.motor_angle_rad,
                  meas.motor_velocity_radps, meas.cable_tension_n, meas.heel_fsr_v, meas.toe_fsr_v});
    rig.step({out.motor_current_a});
  }
  EXPECT_EQ(talus::test::alloc_count_end(), 0u);
}
