#include "sea_law_runner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "talus/laws/stride_plan.hpp"

namespace talus::controller {
namespace {

class AdaptiveRunner : public SeaLawRunner {
 public:
  explicit AdaptiveRunner(const adaptive::AdaptiveLawParams& p) : law_(p) {}
  msg::ControlLaw id() const override { return msg::LAW_ADAPTIVE_BACKSTEPPING; }
  void reset(double applied_force_n) override { law_.reset(applied_force_n); }
  void observe(const laws::SeaMeasurement& m) override { law_.observe({m.x1_m, m.v1_mps, m.x2_m, m.v2_mps}); }
  LawStep step(const laws::SeaMeasurement& m, const laws::HeelReference& r, double, const laws::ActuatorFeedback& fb,
               const adaptive::GaitPhase& phase) override {
    const adaptive::SeaMeasurement am{m.x1_m, m.v1_mps, m.x2_m, m.v2_mps};
    const adaptive::HeelReference ar{r.z_m, r.dz_mps, r.d2z_mps2, r.d3z_mps3, r.d4z_mps4};
    const auto o = law_.step(am, ar, fb.saturated, phase);
    LawStep s;
    s.force_n = o.force_n;
    s.heel_error_m = o.e1_m;
    s.disturbance_estimate_n = o.d_hat_n;
    s.blending = o.blend < 1.0;
    s.fault = o.fault;
    s.fault_reason = o.fault ? adaptive::to_string(o.reason) : "";
    const auto& th = law_.theta_hat();
    s.n_estimates = static_cast<int>(std::min<Eigen::Index>(th.size(), 16));
    for (int i = 0; i < s.n_estimates; ++i) s.estimates[static_cast<std::size_t>(i)] = th(i);
    return s;
  }

 private:
  adaptive::AdaptiveBacksteppingLaw law_;
};

class PidRunner : public SeaLawRunner {
 public:
  PidRunner(const laws::TwoLoopPidParams& p, const std::vector<double>& heel_force) : pid_(p) {
    if (heel_force.empty()) return;
    if (heel_force.size() % 2 == 0 || heel_force.size() > 2 * laws::kMaxPlanHarmonics + 1)
      throw std::invalid_argument("PID heel force: an odd number of Fourier coefficients, at most 2*64+1");
    force_.enabled = true;
    force_.harmonics = static_cast<int>(heel_force.size() / 2);
    std::copy(heel_force.begin(), heel_force.end(), force_.coefficients);
  }
  msg::ControlLaw id() const override { return msg::LAW_PID; }
  void reset(double) override { pid_.reset(); }
  void observe(const laws::SeaMeasurement&) override {}
  LawStep step(const laws::SeaMeasurement& m, const laws::HeelReference& r, double dt_s,
               const laws::ActuatorFeedback& fb, const adaptive::GaitPhase& phase) override {
    laws::SeaLawInput in;
    in.meas = m;
    in.ref = r;
    in.dt_s = dt_s;
    in.actuator = fb;
    if (force_.enabled && phase.period_s > 0.0) {
      // w f(phi) with w the prior's weight (it fades out on a stride of another cadence): d/dt and
      // d2/dt2 by the product rule, f's own from the series (stride_plan_offset: d^k/dt^k = f^(k) / T^k).
      const laws::HeelReference f = laws::stride_plan_offset(force_, phase.phase, phase.period_s);
      const double w = phase.prior_weight, dw = phase.prior_weight_rate, d2w = phase.prior_weight_acc;
      in.known.f_mps2 = w * f.z_m;
      in.known.df_mps3 = dw * f.z_m + w * f.dz_mps;
      in.known.d2f_mps4 = d2w * f.z_m + 2.0 * dw * f.dz_mps + w * f.d2z_mps2;
    }
    const auto o = pid_.step(in);
    LawStep s;
    s.force_n = o.force_n;
    s.heel_error_m = o.heel_error_m;
    if (!std::isfinite(o.force_n)) {
      s.fault = true;
      s.fault_reason = "non-finite force";
      s.force_n = 0.0;
    }
    return s;
  }

 private:
  laws::TwoLoopPid pid_;
  laws::StridePlan force_{};  // the plan's heel force as a series in the phase (disabled: none)
};

}  // namespace

std::unique_ptr<SeaLawRunner> make_adaptive_runner(const adaptive::AdaptiveLawParams& p) {
  return std::make_unique<AdaptiveRunner>(p);
}
std::unique_ptr<SeaLawRunner> make_pid_runner(const laws::TwoLoopPidParams& p,
                                              const std::vector<double>& heel_force_mps2) {
  return std::make_unique<PidRunner>(p, heel_force_mps2);
}

}  // namespace talus::controller
