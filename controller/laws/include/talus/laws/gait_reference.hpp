#pragma once
// Gait-synchronised heel reference from one foot-load sensor (thesis Sec. 3.2, 6.2, Fig. B.7):
// heel strike from the FSR (hysteresis + debounce + refractory time), stride period = time between
// the last two heel strikes, gait phase = time since heel strike / estimated period, reference
// z_href(phase) with analytic derivatives (talus_gait).
//
// Thesis Sec. 6.2: "The system starts to run with the first heel strike. After two heel strikes,
// the system adapts itself to the treadmill speed." Before the first strike the reference holds
// z_href(phase_at_detection) with zero derivatives; between the first and second strike the
// initial period guess is used; from the second strike on the measured period.
#include <cstdint>

#include "talus/laws/sea_law.hpp"

namespace talus::laws {

struct HeelStrikeParams {
  double on_threshold = 0.30;   // normalised load (0..1) that counts as contact
  double off_threshold = 0.15;  // hysteresis: contact ends below this
  double debounce_s = 0.010;    // condition must hold this long (both edges)
  double min_stride_s = 0.40;   // refractory: strikes closer than this are rejected
};

struct HeelStrikeState {
  bool contact = false;
  bool pending = false;  // edge seen, debounce running
  double pending_since_s = 0.0;
  double last_strike_s = -1e300;
};

struct HeelStrikeEvent {
  bool detected = false;
  double time_s = 0.0;  // time of the (debounced) rising crossing, i.e. back-dated by the debounce
};

HeelStrikeEvent heel_strike_step(const HeelStrikeParams& p, HeelStrikeState& s, double t_s, double load) noexcept;

struct StrideEstimatorParams {
  double initial_period_s = 1.0;  // used until two strikes have been seen
  double min_period_s = 0.5;      // measured intervals outside [min, max] are rejected
  double max_period_s = 2.0;      // (e.g. a missed strike doubles the interval)
  double smoothing = 1.0;         // new = old + smoothing (measured - old); 1 = last interval (Fig. B.7)
};

struct StrideEstimatorState {
  double period_s = 1.0;
  double last_strike_s = 0.0;
  std::int64_t strikes = 0;
  std::int64_t rejected = 0;
};

void stride_estimator_reset(const StrideEstimatorParams& p, StrideEstimatorState& s) noexcept;
void stride_estimator_on_strike(const StrideEstimatorParams& p, StrideEstimatorState& s, double strike_time_s) noexcept;

enum class LateStrikePolicy {
  kHold,  // no strike by phase 1 + late_tolerance: blend to the neutral pose z_href(0) and hold
  kWrap,  // keep going periodically with the estimated period
};

// Where in the wearer's own stride the arch sensor fires, learned from the heel and the spring
// (docs/controllers-adaptive.md, "Learned phase at detection"). The arch FSR loads after the heel
// strike, at a point of stance that differs per subject, so a reference timed from it runs behind
// the wearer's own gait z_u by that phase: z_u - r ~ T dphi dr/dt. The wearer's pull on the heel
// is what the spring does not carry, F_w ~ -k (z_t - z_h) (the heel's 0.5 kg and the ground
// reaction neglected), and with a wearer of stiffness K_w, z_u - z_h ~ F_w / K_w. So
//     z_u - r ~ (z_h - r) - (k / K_w)(z_t - z_h)
// is known from the sensors whatever the law does, and once per stride its least-squares lead
// along dr/dt, (sum (z_u - r) dr/dt / sum (dr/dt)^2) / T, moves the offset by `rate` of itself,
// within [min_phase, max_phase]. Ticks with the actuator saturated, the reference blending or
// holding are not used; nor is a stride with fewer than min_usable_fraction of its ticks usable
// (the orthosis then drives the heel, the wearer does not), nor one the law did not drive
// throughout (armed in it, disarmed, faulted or blending in from the measured state: the heel
// then follows something other than the reference, and its lead says nothing about the timing).
struct PhaseCalibrationParams {
  bool enabled = false;
  double rate = 0.5;                        // fraction of one stride's measured lead applied at its end
  double min_phase = 0.0;                   // the arch sensor cannot fire before the heel strike
  double max_phase = 0.15;                  // foot flat is reached by ~15 % of the stride in walking
  double min_usable_fraction = 0.5;         // of a stride's ticks; fewer and the stride is not learned from
  double spring_to_wearer_stiffness = 1.0;  // k / K_w: the wearer's ankle as stiff as the series spring
};

struct GaitReferenceParams {
  HeelStrikeParams strike{};
  StrideEstimatorParams stride{};
  double phase_at_detection = 0.0;  // gait phase at which the sensor fires (0: arch FSR taken as heel strike)
  double lever_arm_m = 0.086;       // z_h = -L sin(theta), Appendix C line 133
  LateStrikePolicy late = LateStrikePolicy::kHold;
  double late_tolerance = 0.5;  // phase overrun tolerated before holding
  // Every change of trajectory (first strike, each strike's phase reset, a new period estimate,
  // hold) is blended over blend_s with a C4 smoothstep, so z_href stays 4 times continuously
  // differentiable (the backstepping law differentiates it 4 times). 0 = switch abruptly (thesis).
  double blend_s = 0.05;
  PhaseCalibrationParams calibration{};
};

// One piece of reference: periodic from a heel strike with a period, or a hold.
struct ReferenceSegment {
  bool hold = true;
  double start_s = 0.0;
  double period_s = 1.0;
  double hold_z_m = 0.0;
  double phase0 = 0.0;  // gait phase at start_s (the phase at detection when the segment began)
};

// Switches that arrive while an earlier blend is still running are nested:
// r = blend(...blend(blend(seg[0], seg[1], t_1), seg[2], t_2)..., seg[n-1], t_{n-1}).
inline constexpr int kMaxReferenceSegments = 4;

struct GaitReferenceState {
  HeelStrikeState strike{};
  StrideEstimatorState stride{};
  bool started = false;
  ReferenceSegment seg[kMaxReferenceSegments]{};
  double switch_s[kMaxReferenceSegments]{};  // switch_s[j]: blend into seg[j] began (j >= 1)
  int n_seg = 1;
  bool blending = false;  // the last step's output was still blending into the current segment
  // Learned phase at detection (PhaseCalibrationParams) and this stride's sums for it.
  double phase_offset = 0.0;
  double sum_lead_dr = 0.0;  // sum of (z_u - r) dr/dt [m^2/s], z_u the wearer's own heel (estimated)
  double sum_dr_dr = 0.0;    // sum of (dr/dt)^2 [m^2/s^2]
  std::int64_t ticks_used = 0, ticks_seen = 0;
  bool stride_undriven = false;  // a tick of this stride was not driven: it is not learned from
  std::int64_t calibration_updates = 0;
  double last_calibration_step = 0.0;  // the phase offset's change at its last update
  const ReferenceSegment& current() const { return seg[n_seg - 1]; }
};

struct GaitReferenceOutput {
  HeelReference ref{};
  double phase = 0.0;        // phase of the current segment (1 while holding)
  double period_s = 0.0;     // current period estimate
  double blend = 1.0;        // weight of the current segment (1 = not blending)
  bool heel_strike = false;  // a strike was confirmed in this tick
  bool started = false;
  std::int64_t strikes = 0;
  double phase_at_strike = 0.0;  // the current segment's phase at its strike (its phase at detection)
};

void gait_reference_reset(const GaitReferenceParams& p, GaitReferenceState& s) noexcept;
GaitReferenceOutput gait_reference_step(const GaitReferenceParams& p, GaitReferenceState& s, double t_s,
                                        double load) noexcept;

// One control tick for the learned phase at detection: error_m = z_h - r, deflection_m = z_t - z_h
// (the series spring), dr/dt of the reference gait_reference_step returned; driving = the law
// tracked this reference on this tick (armed, not faulted, past its start-up blend), saturated =
// the actuator clipped. Does nothing unless p.calibration.enabled.
void gait_phase_calibration_observe(const GaitReferenceParams& p, GaitReferenceState& s, double error_m,
                                    double deflection_m, double dz_ref_mps, bool driving, bool saturated) noexcept;

// The reference the current state gives at time t_s (>= the last step's time): no new strike
// assumed, blends continue. For a preview r(t + tau) (reference_shaper.hpp); the state is not changed.
HeelReference gait_reference_at(const GaitReferenceParams& p, const GaitReferenceState& s, double t_s) noexcept;

// s(tau) = 126 tau^5 - 420 tau^6 + 540 tau^7 - 315 tau^8 + 70 tau^9 and its derivatives d^k s/dtau^k,
// k = 0..4 (zero derivatives up to 4th order at both ends); clamped outside [0, 1].
void smoothstep9(double tau, double out[5]) noexcept;

// r = a + s (b - a) with s = smoothstep9((t - t0)/T), derivatives by the Leibniz rule.
HeelReference blend_references(const HeelReference& a, const HeelReference& b, double t_s, double t0_s,
                               double blend_s) noexcept;

}  // namespace talus::laws
