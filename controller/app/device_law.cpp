#include "device_law.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sea_law_runner.hpp"
#include "talus/cable_law/switched_cable_law.hpp"
#include "talus/gait/ankle_reference.hpp"
#include "talus/laws/force_to_current.hpp"
#include "talus/laws/gait_reference.hpp"
#include "talus/laws/reference_shaper.hpp"
#include "talus/laws/step_reference.hpp"
#include "talus/laws/stride_plan.hpp"
#include "talus/sim/sensors.hpp"

namespace talus::controller {
namespace {

class SeaDeviceLaw : public DeviceLaw {
 public:
  SeaDeviceLaw(const ControllerConfig& c, msg::ControlLaw law)
      : cfg_(c),
        runner_(law == msg::LAW_PID
                    ? make_pid_runner(pid_params(c), c.reference.plan_pid_heel_force && c.reference.plan.enabled
                                                         ? c.reference.plan_heel_force_mps2
                                                         : std::vector<double>{})
                    : make_adaptive_runner(adaptive_params(c))) {
    laws::gait_reference_reset(cfg_.reference.gait, gait_);
    shaping_ = shaping_params(cfg_);
    if (shaping_.enabled && !shaping_.actuator.complete()) {
      throw std::invalid_argument(cfg_.file +
                                  ": reference.shaping.enabled needs reference.shaping.motor_file "
                                  "(bus voltage, terminal resistance) and a complete actuator: section");
    }
  }
  msg::ControlLaw id() const override { return runner_->id(); }
  void reset() override {
    // Unpowered at arming: zero current is F = the reflected mass's weight in the law's terms.
    runner_->reset(cfg_.model.weightless_force_n());
    feedback_ = {};
  }

  double current_limit_a() const override { return cfg_.actuator.current_limit_a; }
  double phase_at_detection() const override { return gait_.phase_offset; }
  LawOutput step(const msg::SensorSample& s, bool enabled, const CurrentWindow& w, msg::ControllerState& st) override {
    adaptive::GaitPhase phase;
    const laws::HeelReference target = reference(s, phase);
    // The reference the law tracks: the target reshaped to what the actuator can follow, by the
    // subject's stride plan (a periodic offset in the phase) or by the shaper.
    const laws::HeelReference ref =
        shaping_.enabled
            ? laws::reference_shaper_step(shaping_, shaper_, reference_at(s, shaping_.preview()), cfg_.control_period_s)
            : planned(target, phase, static_cast<double>(s.hw_time_ns()) * 1e-9);
    const laws::SeaMeasurement m{s.transmission_position_m(), s.transmission_velocity_mps(), s.heel_position_m(),
                                 s.heel_velocity_mps()};
    LawOutput out;
    LawStep step;
    double force_cmd_n = 0.0;
    if (!enabled) runner_->observe(m);
    if (enabled) {
      step = runner_->step(m, ref, cfg_.control_period_s, feedback_, phase);
      if (step.fault || !std::isfinite(step.force_n)) {
        out.fault = true;
        out.fault_reason = step.fault ? step.fault_reason : "non-finite force";
      } else {
        // The reflected inertia in the law's m1 has no weight: take its m*g back out of the command.
        const double weightless_n = cfg_.model.weightless_force_n();
        force_cmd_n = step.force_n - weightless_n;
        const auto cur = laws::force_to_current(force_cmd_n, cfg_.actuator, m.v1_mps, w.lo_a, w.hi_a);
        feedback_.saturated = cur.saturated;
        feedback_.applied_force_n = cur.force_applied_n + weightless_n;  // in the law's terms
        out.current_a = cur.current_a;
        out.force_n = cur.force_applied_n;
        out.saturated = cur.saturated;
      }
    }
    // Every tick is seen: a stride armed, disarmed or faulted part-way, or with the law blending in
    // from the measured state, is not learned from.
    if (cfg_.reference.source == ReferenceSource::Fsr)
      laws::gait_phase_calibration_observe(cfg_.reference.gait, gait_, m.x2_m - target.z_m, m.x1_m - m.x2_m,
                                           target.dz_mps, enabled && !out.fault && !step.blending, out.saturated);
    out.reference = ref;
    out.target = target;
    // The state reports the target (the gait the wearer should get), and the error against it.
    st.tracked(msg::TRACKED_HEEL_POSITION_M);
    st.reference(target.z_m);
    st.measured(m.x2_m);
    st.error(target.z_m - m.x2_m);
    st.gait_phase(phase.phase);
    st.stride_period_s(phase.period_s);
    st.stride_count(strides_);
    st.active_sublaw(msg::SUBLAW_NONE);
    st.healthy_reference(0.0);
    st.perturbation_prescribed(0.0);
    st.cable_slack(false);
    st.disturbance_estimate(step.disturbance_estimate_n);
    st.adaptive_estimates().clear();
    for (int i = 0; i < step.n_estimates; ++i)
      st.adaptive_estimates().push_back(step.estimates[static_cast<std::size_t>(i)]);
    st.force_command_n(force_cmd_n);
    st.reference_blending(step.blending);
    return out;
  }

 private:
  laws::HeelReference reference(const msg::SensorSample& s, adaptive::GaitPhase& phase) {
    const auto& r = cfg_.reference;
    const double t_s = static_cast<double>(s.hw_time_ns()) * 1e-9;
    if (r.source == ReferenceSource::SimTruth) {
      phase.phase = s.truth().gait_phase();
      phase.period_s = s.truth().stride_period_s();
      return r.printed_derivatives ? gait::heel_reference_thesis_printed(phase.phase)
                                   : gait::heel_reference(phase.phase, phase.period_s, r.gait.lever_arm_m);
    }
    if (r.source == ReferenceSource::Step) return laws::step_reference(r.step, t_s);
    const double load = fsr_.force_from_voltage(s.arch_fsr_v()) / r.arch_fsr_full_load_n;
    const auto o = laws::gait_reference_step(r.gait, gait_, t_s, std::min(1.0, load));
    phase.phase = o.phase;
    phase.period_s = o.period_s;
    phase.strikes = o.strikes;
    phase.phase_at_strike = o.phase_at_strike;
    strides_ = static_cast<uint32_t>(o.strikes);
    return o.ref;
  }

  // The target with the stride plan's offset while the stride is the plan's (its period within the
  // tolerance), faded in and out with the reference's C4 blend so the law's d4r/dt4 stays bounded.
  laws::HeelReference planned(const laws::HeelReference& target, adaptive::GaitPhase& phase, double t_s) {
    const auto& r = cfg_.reference;
    if (!r.plan.enabled) return target;
    const bool period_known = phase.period_s > 0.0 && (r.source != ReferenceSource::Fsr || phase.strikes >= 2);
    const bool period_fits = std::abs(phase.period_s - r.plan.period_s) <= r.plan_period_tolerance * r.plan.period_s;
    // The plan's heel force (the adaptive phase model's prior) is the subject's on the plan's stride: it
    // applies from the start, the stride taken to be the plan's until a measured period says otherwise.
    set_engaged(prior_, !period_known || period_fits, t_s);
    double s[5];
    laws::smoothstep9((t_s - prior_.switch_s) / r.plan_fade_s, s);
    const double sign = prior_.engaged ? 1.0 : -1.0;
    phase.prior_weight = prior_.engaged ? s[0] : 1.0 - s[0];
    phase.prior_weight_rate = sign * s[1] / r.plan_fade_s;
    phase.prior_weight_acc = sign * s[2] / (r.plan_fade_s * r.plan_fade_s);
    // The heel offset is indexed by the reference's phase: it applies once the learned phase at detection
    // has settled (on a mistimed reference it pushes at the wrong moment), on a measured stride of its period.
    const bool settled =
        r.source != ReferenceSource::Fsr || !r.gait.calibration.enabled ||
        (gait_.calibration_updates > 0 && std::abs(gait_.last_calibration_step) <= r.plan_settled_phase);
    set_engaged(offset_, settled && period_known && period_fits, t_s);
    const laws::HeelReference with = laws::apply_stride_plan(r.plan, target, phase.phase, phase.period_s);
    return offset_.engaged ? laws::blend_references(target, with, t_s, offset_.switch_s, r.plan_fade_s)
                           : laws::blend_references(with, target, t_s, offset_.switch_s, r.plan_fade_s);
  }
  struct Engagement {
    bool engaged = false;
    double switch_s = -1e300;  // when it last engaged or disengaged (faded over plan_fade_s from then)
  };
  static void set_engaged(Engagement& e, bool want, double t_s) {
    if (want == e.engaged) return;
    e.engaged = want;
    e.switch_s = t_s;
  }

  // The target reference `ahead_s` after this sample, as the reference generator's state has it now.
  laws::HeelReference reference_at(const msg::SensorSample& s, double ahead_s) const {
    const auto& r = cfg_.reference;
    const double t_s = static_cast<double>(s.hw_time_ns()) * 1e-9 + ahead_s;
    if (r.source == ReferenceSource::SimTruth) {
      const double period = s.truth().stride_period_s();
      double phase = s.truth().gait_phase() + ahead_s / period;
      phase -= std::floor(phase);
      return r.printed_derivatives ? gait::heel_reference_thesis_printed(phase)
                                   : gait::heel_reference(phase, period, r.gait.lever_arm_m);
    }
    if (r.source == ReferenceSource::Step) return laws::step_reference(r.step, t_s);
    return laws::gait_reference_at(r.gait, gait_, t_s);
  }

  ControllerConfig cfg_;
  laws::ReferenceShaperParams shaping_{};
  laws::ReferenceShaperState shaper_{};
  std::unique_ptr<SeaLawRunner> runner_;
  laws::GaitReferenceState gait_{};
  laws::ActuatorFeedback feedback_{};
  sim::Fsr402 fsr_;
  uint32_t strides_ = 0;
  Engagement offset_{};             // the stride plan's heel offset
  Engagement prior_{true, -1e300};  // its heel force, the phase model's prior: on from the start
};

class CableDeviceLaw : public DeviceLaw {
 public:
  explicit CableDeviceLaw(const ControllerConfig& c)
      : law_(c.switched_cable), limit_a_(c.switched_cable.actuator.current_limit_a) {}
  msg::ControlLaw id() const override { return msg::LAW_SWITCHED_CABLE; }
  void reset() override { law_.restart(); }
  double current_limit_a() const override { return limit_a_; }

  LawOutput step(const msg::SensorSample& s, bool enabled, const CurrentWindow& w, msg::ControllerState& st) override {
    cable_law::CableLawInput in;
    in.time_s = static_cast<double>(s.hw_time_ns()) * 1e-9;
    in.ankle_angle_rad = s.ankle_angle_rad();
    in.ankle_velocity_radps = s.ankle_velocity_radps();
    in.motor_angle_rad = s.motor_angle_rad();
    in.motor_velocity_radps = s.motor_velocity_radps();
    in.cable_tension_n = s.cable_tension_n();
    in.heel_fsr_v = s.heel_fsr_v();
    in.toe_fsr_v = s.toe_fsr_v();
    // The law keeps switching and phase state current even while disarmed; only its output
    // is withheld.
    const auto o = law_.step(in);
    const auto& ls = law_.state();
    LawOutput out;
    if (o.fault) {
      out.fault = true;
      out.fault_reason = ls.fault_reason;
    } else if (enabled) {
      out.current_a = std::clamp(o.motor_current_a, w.lo_a, w.hi_a);
      out.torque_nm = o.motor_current_a != 0.0 ? o.motor_torque_nm * out.current_a / o.motor_current_a : 0.0;
      out.saturated = o.saturated || out.current_a != o.motor_current_a;
    }
    st.tracked(ls.tracked == cable_law::Tracked::AnkleAngle ? msg::TRACKED_ANKLE_ANGLE_RAD
                                                            : msg::TRACKED_CABLE_TENSION_N);
    st.reference(ls.reference);
    st.measured(ls.measured);
    st.error(ls.error);
    st.gait_phase(ls.phase.phase);
    st.stride_period_s(ls.phase.period_in_use_s);
    st.stride_count(ls.phase.stride_count);
    switch (o.sublaw) {
      case cable_law::SubLaw::Perturbation:
        st.active_sublaw(msg::SUBLAW_PERTURBATION);
        break;
      case cable_law::SubLaw::Tensioning:
        st.active_sublaw(msg::SUBLAW_TENSIONING);
        break;
      case cable_law::SubLaw::Swing:
        st.active_sublaw(msg::SUBLAW_SWING);
        break;
      default:
        st.active_sublaw(msg::SUBLAW_NONE);
    }
    st.healthy_reference(ls.healthy_angle_rad);
    st.perturbation_prescribed(o.sublaw == cable_law::SubLaw::Perturbation ? ls.perturbation.prescribed_rad : 0.0);
    st.cable_slack(ls.slack);
    st.force_command_n(0.0);
    return out;
  }

 private:
  cable_law::SwitchedCableLaw law_;
  double limit_a_;
};

}  // namespace

std::unique_ptr<DeviceLaw> make_device_law(const ControllerConfig& cfg, msg::ControlLaw law) {
  if (law == msg::LAW_SWITCHED_CABLE) return std::make_unique<CableDeviceLaw>(cfg);
  return std::make_unique<SeaDeviceLaw>(cfg, law);
}

void fill_answer(msg::DeviceId device, const msg::SensorSample& s, uint64_t seq, msg::ControlLaw law, const Answer& a,
                 const std::string& fault_reason, int64_t publish_time_ns, msg::ActuatorCommand& c,
                 msg::ControllerState& st) {
  c.device_id(device);
  c.sequence_number(seq);
  c.sample_sequence_number(s.sequence_number());
  c.sample_hw_time_ns(s.hw_time_ns());
  c.law(law);
  c.mode(a.mode);
  c.motor_current_a(a.out.current_a);
  c.force_n(a.out.force_n);
  c.torque_nm(a.out.torque_nm);
  c.saturated(a.out.saturated);
  c.publish_time_ns(publish_time_ns);
  st.device_id(device);
  st.sequence_number(seq);
  st.sample_sequence_number(s.sequence_number());
  st.publish_time_ns(publish_time_ns);
  st.law(law);
  st.mode(a.mode);
  st.current_command_a(a.out.current_a);
  st.current_saturated(a.out.saturated);
  if (a.mode == msg::MODE_FAULT) {
    st.fault_reason(fault_reason.size() > 95 ? fault_reason.substr(0, 95) : fault_reason);
  } else {
    st.fault_reason("");
  }
}

}  // namespace talus::controller
