#include "talus/laws/gait_reference.hpp"

#include <algorithm>
#include <cmath>

namespace talus::laws {

HeelStrikeEvent heel_strike_step(const HeelStrikeParams& p, HeelStrikeState& s, double t_s, double load) noexcept {
  HeelStrikeEvent ev;
  const bool crossing = s.contact ? load < p.off_threshold : load > p.on_threshold;
  if (!crossing) {
    s.pending = false;
    return ev;
  }
  if (!s.pending) {
    s.pending = true;
    s.pending_since_s = t_s;
  }
  if (t_s - s.pending_since_s + 1e-12 < p.debounce_s) return ev;
  s.pending = false;
  s.contact = !s.contact;
  if (s.contact && s.pending_since_s - s.last_strike_s >= p.min_stride_s) {
    ev.detected = true;
    ev.time_s = s.pending_since_s;
    s.last_strike_s = s.pending_since_s;
  }
  return ev;
}

void stride_estimator_reset(const StrideEstimatorParams& p, StrideEstimatorState& s) noexcept {
  s = StrideEstimatorState{};
  s.period_s = p.initial_period_s;
}

void stride_estimator_on_strike(const StrideEstimatorParams& p, StrideEstimatorState& s,
                                double strike_time_s) noexcept {
  if (s.strikes > 0) {
    const double measured = strike_time_s - s.last_strike_s;
    if (measured >= p.min_period_s && measured <= p.max_period_s) {
      // First measured interval replaces the guess outright; later ones are (optionally) smoothed.
      const double a = s.strikes == 1 ? 1.0 : p.smoothing;
      s.period_s += a * (measured - s.period_s);
    } else {
      ++s.rejected;
    }
  }
  s.last_strike_s = strike_time_s;
  ++s.strikes;
}

void smoothstep9(double tau, double o[5]) noexcept {
  if (tau <= 0.0 || tau >= 1.0) {
    o[0] = tau <= 0.0 ? 0.0 : 1.0;
    o[1] = o[2] = o[3] = o[4] = 0.0;
    return;
  }
  const double t = tau, t2 = t * t, t3 = t2 * t, t4 = t3 * t, t5 = t4 * t, t6 = t5 * t, t7 = t6 * t, t8 = t7 * t,
               t9 = t8 * t;
  o[0] = 126 * t5 - 420 * t6 + 540 * t7 - 315 * t8 + 70 * t9;
  o[1] = 630 * t4 - 2520 * t5 + 3780 * t6 - 2520 * t7 + 630 * t8;
  o[2] = 2520 * t3 - 12600 * t4 + 22680 * t5 - 17640 * t6 + 5040 * t7;
  o[3] = 7560 * t2 - 50400 * t3 + 113400 * t4 - 105840 * t5 + 35280 * t6;
  o[4] = 15120 * t - 151200 * t2 + 453600 * t3 - 529200 * t4 + 211680 * t5;
}

HeelReference blend_references(const HeelReference& a, const HeelReference& b, double t_s, double t0_s,
                               double blend_s) noexcept {
  if (!(blend_s > 0.0) || t_s - t0_s >= blend_s) return b;
  double s[5];
  smoothstep9((t_s - t0_s) / blend_s, s);
  double scale = 1.0;
  for (int k = 1; k < 5; ++k) {
    scale /= blend_s;
    s[k] *= scale;  // d^k s / dt^k
  }
  const double da[5] = {a.z_m, a.dz_mps, a.d2z_mps2, a.d3z_mps3, a.d4z_mps4};
  const double db[5] = {b.z_m, b.dz_mps, b.d2z_mps2, b.d3z_mps3, b.d4z_mps4};
  double r[5];
  static constexpr double kBinom[5][5] = {
      {1, 0, 0, 0, 0}, {1, 1, 0, 0, 0}, {1, 2, 1, 0, 0}, {1, 3, 3, 1, 0}, {1, 4, 6, 4, 1}};
  for (int n = 0; n < 5; ++n) {
    r[n] = da[n];
    for (int k = 0; k <= n; ++k) r[n] += kBinom[n][k] * s[k] * (db[n - k] - da[n - k]);
  }
  return HeelReference{r[0], r[1], r[2], r[3], r[4]};
}

namespace {
double segment_phase(const ReferenceSegment& g, double t_s) { return g.phase0 + (t_s - g.start_s) / g.period_s; }

void clear_stride_sums(GaitReferenceState& s) {
  s.sum_lead_dr = s.sum_dr_dr = 0.0;
  s.ticks_used = s.ticks_seen = 0;
  s.stride_undriven = false;
}

// End of a stride: move the phase offset by `rate` of the stride's measured lead.
void calibrate_at_strike(const PhaseCalibrationParams& c, GaitReferenceState& s, double period_s) {
  const bool enough = !s.stride_undriven && s.ticks_seen > 0 &&
                      s.ticks_used >= c.min_usable_fraction * static_cast<double>(s.ticks_seen);
  if (c.enabled && enough && s.sum_dr_dr > 0.0 && period_s > 0.0) {
    const double lead = s.sum_lead_dr / s.sum_dr_dr / period_s;
    // The first measured lead is taken whole (nothing to average it with yet, as the stride estimator
    // takes its first interval), later ones by `rate`.
    const double rate = s.calibration_updates == 0 ? 1.0 : c.rate;
    const double before = s.phase_offset;
    s.phase_offset = std::clamp(s.phase_offset + rate * lead, c.min_phase, c.max_phase);
    s.last_calibration_step = s.phase_offset - before;
    ++s.calibration_updates;
  }
  clear_stride_sums(s);
}

HeelReference eval_segment(const GaitReferenceParams& p, const ReferenceSegment& g, double t_s) {
  if (g.hold) return HeelReference{g.hold_z_m, 0.0, 0.0, 0.0, 0.0};
  double phase = segment_phase(g, t_s);
  phase -= std::floor(phase);
  return gait::heel_reference(phase, g.period_s, p.lever_arm_m);
}

// Drop segments whose successor's blend has completed (exact: the blend output then equals the
// successor), then push. A full stack drops its oldest entry (a tiny step; needs 4 switches
// within one blend time).
void switch_to(const GaitReferenceParams& p, GaitReferenceState& s, const ReferenceSegment& next, double t_s) {
  int first = 0;
  for (int j = 1; j < s.n_seg; ++j) {
    if (t_s - s.switch_s[j] >= p.blend_s) first = j;
  }
  if (s.n_seg - first == kMaxReferenceSegments) ++first;
  for (int j = first; j < s.n_seg; ++j) {
    s.seg[j - first] = s.seg[j];
    s.switch_s[j - first] = s.switch_s[j];
  }
  s.n_seg -= first;
  s.seg[s.n_seg] = next;
  s.switch_s[s.n_seg] = t_s;
  ++s.n_seg;
}
}  // namespace

void gait_reference_reset(const GaitReferenceParams& p, GaitReferenceState& s) noexcept {
  s = GaitReferenceState{};
  stride_estimator_reset(p.stride, s.stride);
  s.n_seg = 1;
  s.seg[0].hold = true;
  s.seg[0].hold_z_m = gait::heel_reference(p.phase_at_detection, s.stride.period_s, p.lever_arm_m).z_m;
  s.switch_s[0] = -1e300;
  s.phase_offset = p.phase_at_detection;  // learning keeps it in [min_phase, max_phase] (config checks the start)
}

void gait_phase_calibration_observe(const GaitReferenceParams& p, GaitReferenceState& s, double error_m,
                                    double deflection_m, double dz_ref_mps, bool driving, bool saturated) noexcept {
  if (!p.calibration.enabled || !s.started || s.current().hold) return;
  ++s.ticks_seen;
  if (!driving) s.stride_undriven = true;
  const double wearer_lead_m = error_m - p.calibration.spring_to_wearer_stiffness * deflection_m;  // z_u - r
  if (!driving || saturated || s.blending || !std::isfinite(wearer_lead_m) || !std::isfinite(dz_ref_mps)) return;
  ++s.ticks_used;
  s.sum_lead_dr += wearer_lead_m * dz_ref_mps;
  s.sum_dr_dr += dz_ref_mps * dz_ref_mps;
}

HeelReference gait_reference_at(const GaitReferenceParams& p, const GaitReferenceState& s, double t_s) noexcept {
  HeelReference r = eval_segment(p, s.seg[0], t_s);
  for (int j = 1; j < s.n_seg; ++j) {
    r = blend_references(r, eval_segment(p, s.seg[j], t_s), t_s, s.switch_s[j], p.blend_s);
  }
  return r;
}

GaitReferenceOutput gait_reference_step(const GaitReferenceParams& p, GaitReferenceState& s, double t_s,
                                        double load) noexcept {
  GaitReferenceOutput out;
  const auto ev = heel_strike_step(p.strike, s.strike, t_s, load);
  if (ev.detected) {
    const bool was_periodic = s.started && !s.current().hold;
    const double ended_period_s = s.current().period_s;
    stride_estimator_on_strike(p.stride, s.stride, ev.time_s);
    if (was_periodic) calibrate_at_strike(p.calibration, s, ended_period_s);
    s.started = true;
    out.heel_strike = true;
    // Phase counts from the (back-dated) crossing; the blend starts now.
    switch_to(p, s, ReferenceSegment{false, ev.time_s, s.stride.period_s, 0.0, s.phase_offset}, t_s);
  } else if (s.started && !s.current().hold && p.late == LateStrikePolicy::kHold &&
             segment_phase(s.current(), t_s) > 1.0 + p.late_tolerance) {
    const double period = s.current().period_s;
    switch_to(p, s, ReferenceSegment{true, t_s, period, gait::heel_reference(0.0, period, p.lever_arm_m).z_m, 0.0},
              t_s);
    clear_stride_sums(s);  // a held stride teaches nothing about the timing
  }
  out.started = s.started;
  out.strikes = s.stride.strikes;
  out.period_s = s.stride.period_s;
  const ReferenceSegment& cur = s.current();
  out.phase = cur.hold ? (s.started ? 1.0 : s.phase_offset) : std::fmod(segment_phase(cur, t_s), 1.0);
  out.phase_at_strike = cur.hold ? 0.0 : cur.phase0;
  out.ref = gait_reference_at(p, s, t_s);
  if (s.n_seg > 1 && p.blend_s > 0.0) {
    double w[5];
    smoothstep9((t_s - s.switch_s[s.n_seg - 1]) / p.blend_s, w);
    out.blend = w[0];
  }
  s.blending = out.blend < 1.0;
  return out;
}

}  // namespace talus::laws
