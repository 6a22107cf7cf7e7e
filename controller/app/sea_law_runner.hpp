#pragma once
// Runs one series-elastic law (adaptive backstepping or two-loop PID) behind one interface,
// so the process does not care which law it drives. Thin: the laws live in talus_adaptive
// and talus_laws; this only adapts their inputs and outputs.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "talus/adaptive/backstepping_law.hpp"
#include "talus/contracts.hpp"
#include "talus/laws/two_loop_pid.hpp"

namespace talus::controller {

struct LawStep {
  double force_n = 0.0;
  double heel_error_m = 0.0;
  double disturbance_estimate_n = 0.0;
  bool blending = false;
  bool fault = false;
  const char* fault_reason = "";
  std::array<double, 16> estimates{};
  int n_estimates = 0;
};

class SeaLawRunner {
 public:
  virtual ~SeaLawRunner() = default;
  virtual msg::ControlLaw id() const = 0;
  // On arming: estimates cleared, start-up blend restarts from the measured state and from
  // `applied_force_n`, the force F (law terms) the actuator applies now.
  virtual void reset(double applied_force_n) = 0;
  // Every sample while the law is not driving: estimators that need no force keep following the
  // plant (the adaptive law's disturbance observer); the PID has none, its integrators wait.
  virtual void observe(const laws::SeaMeasurement& m) = 0;
  // `phase`: the stride phase the reference runs on, its period (0: unknown), the heel strikes it has
  // counted (-1: not known) and its phase at the strike. The adaptive law's phase model reads them.
  virtual LawStep step(const laws::SeaMeasurement& m, const laws::HeelReference& r, double dt_s,
                       const laws::ActuatorFeedback& fb, const adaptive::GaitPhase& phase = {}) = 0;
};

std::unique_ptr<SeaLawRunner> make_adaptive_runner(const adaptive::AdaptiveLawParams& p);
// `heel_force_mps2`: the stride plan's heel force [c0, a_1, b_1, ...] (a_4 d along the plan, in the
// gait phase) to feed forward, weighted by the phase's prior_weight as the adaptive law's prior is;
// empty: none, the thesis's PID.
std::unique_ptr<SeaLawRunner> make_pid_runner(const laws::TwoLoopPidParams& p,
                                              const std::vector<double>& heel_force_mps2 = {});

}  // namespace talus::controller
