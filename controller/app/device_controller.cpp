#include "device_controller.hpp"

#include <algorithm>
#include <cmath>

#include "spring_guard.hpp"

namespace talus::controller {

DeviceController::DeviceController(const ControllerConfig& cfg, msg::ControlLaw law)
    : cfg_(cfg), law_(make_device_law(cfg, law)) {
  if (cfg.device.kind == msg::DEVICE_KIND_SERIES_ELASTIC) {
    guard_ = {cfg.output.spring_guard_m, cfg.model.design().m1_kg, cfg.model.plant.k_npm};
  }
}

void DeviceController::select(msg::ControlLaw law) {
  law_ = make_device_law(cfg_, law);
  faulted_ = false;
  fault_reason_.clear();
}

CurrentWindow DeviceController::window() const {
  const double limit = law_->current_limit_a();
  const double dt = cfg_.control_period_s;
  const double ramp = cfg_.output.arming_ramp_s;
  // The step about to be answered is number enabled_steps_ + 1 since enabling.
  const double envelope =
      ramp > 0.0 ? std::min(limit, limit * static_cast<double>(enabled_steps_ + 1) * dt / ramp) : limit;
  const double step = cfg_.output.slew_a_per_s * dt;
  CurrentWindow w;
  w.lo_a = std::max(-envelope, last_current_a_ - step);
  w.hi_a = std::min(envelope, last_current_a_ + step);
  if (w.lo_a > w.hi_a) w.lo_a = w.hi_a = std::clamp(0.0, w.lo_a, w.hi_a);  // cannot happen: envelope grows
  return w;
}

Answer DeviceController::answer(const msg::SensorSample& s, bool enabled, msg::ControllerState& st) {
  if (enabled && !enabled_) {
    law_->reset();  // from the measured state: the start-up blend, estimators kept
    faulted_ = false;
    fault_reason_.clear();
    enabled_steps_ = 0;
    last_current_a_ = 0.0;
  }
  enabled_ = enabled;
  st.disturbance_estimate(0.0);
  st.adaptive_estimates().clear();  // keeps its capacity: no allocation per sample
  st.force_command_n(0.0);
  st.reference_blending(false);
  const bool drive = enabled && !faulted_;
  Answer a;
  CurrentWindow w = window();
  bool guarded = false;
  if (drive) {
    w = spring_guard(w, s.spring_deflection_m(), s.heel_velocity_mps() - s.transmission_velocity_mps(), guard_,
                     guarded);
  }
  guarded_ticks_ += guarded;
  a.out = law_->step(s, drive, w, st);
  if (a.out.fault && !faulted_) {
    faulted_ = true;
    fault_reason_ = a.out.fault_reason;
    a.newly_faulted = true;
  }
  a.mode = drive ? msg::MODE_TRACKING : msg::MODE_ZERO_OUTPUT;
  if (faulted_) {
    a.mode = msg::MODE_FAULT;
    a.out = LawOutput{};
  }
  if (!std::isfinite(a.out.current_a)) a.out = LawOutput{};  // the law's fault check sees it next
  last_current_a_ = a.out.current_a;
  if (drive) ++enabled_steps_;
  return a;
}

}  // namespace talus::controller
