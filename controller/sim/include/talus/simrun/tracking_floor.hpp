#pragma once
// The tracking floor (issue 18 item 3): the best periodic heel tracking any controller could
// reach on one stride of a world, with the actuator's limits and knowing the whole stride in
// advance. A bound to judge the laws against, not a controller.
//
// Model (linear, time-varying over the stride; the plant of talus_plant with its nonlinear
// parts bounded conservatively, docs/controllers.md "The tracking floor"):
//   (m1 + eta J n^2) dv1/dt = F - k (x1 - x2) - m1 g - c1 v1                       (eq. 4.1 + screw)
//   m2 dv2/dt = k (x1 - x2) - m2 g - c2 v2 + d(phi) + K(phi)(z_u - x2) + B(phi)(dz_u - v2)  (eq. 4.2 + wearer)
// F is the net force the screw puts on the nut: |F| <= eta n kt I_max - Coulomb (current limit)
// and |F + eta n^2 kt^2 v1 / R| <= eta n kt U_bus / R - Coulomb (back-EMF at the bus voltage).
// The input is held over each grid step; the state is periodic over the stride. The heel
// reference is the wearer's own gait shifted in time, z_ref(t) = z_u(t + shift), the shift
// searched over: a reference timed from a sensor is the gait shifted, so the floor is the
// best over every timing a detector could give.
#include <array>
#include <string>
#include <vector>

#include "stride_plan_file.hpp"
#include "talus/laws/sea_law.hpp"
#include "talus/world/sea_world.hpp"

namespace talus::simrun {

struct FloorOptions {
  double step_s = 0.002;  // input grid (zero-order hold)
  int substeps = 20;      // RK4 substeps per grid step for the time-varying terms
  // Reference shifts searched [s]: + leads the wearer's gait, - lags it.
  double shift_min_s = -0.06, shift_max_s = 0.04, shift_step_s = 0.01;
  int max_iterations = 20000;  // ADMM
  // The share of both limits the floor may use (1: all of it; less leaves a follower room to
  // correct without saturating). The unsaturated floor holds every command a further
  // unsaturated_margin inside (a law that never saturates).
  double limit_fill = 1.0;
  double unsaturated_margin = 0.05;
};

struct FloorResult {
  std::string error;       // why this world has no floor (talus-sim's table), else empty
  bool converged = false;  // every solve met its tolerance
  double period_s = 0.0;
  double limit_fill = 1.0;              // FloorOptions::limit_fill it was solved with
  double rms_m = 0.0, max_abs_m = 0.0;  // at the best shift
  double shift_s = 0.0;                 // the best shift
  double rms_vs_gait_m = 0.0;           // at shift 0: tracking the wearer's own gait
  double force_limit_fraction = 0.0;    // share of the stride at the current limit (best shift)
  double voltage_limit_fraction = 0.0;  // share on the back-EMF line
  double limit_fraction = 0.0;          // at either
  // Share of the stride at either limit in each tenth of its phase (0: heel strike); sums to limit_fraction.
  std::array<double, 10> limit_by_tenth{};
  double rms_unsaturated_m = 0.0;  // the best at the best shift that never reaches a limit
  double force_limit_n = 0.0, stall_force_n = 0.0, emf_n_s_per_m = 0.0;  // the bounds used
  int iterations = 0;                                                    // ADMM, all solves
  // One stride at the best shift, on the grid: time, reference, heel, nut force, nut position
  // and speed (the plan a controller could follow).
  std::vector<double> t_s, reference_m, heel_m, force_n, nut_m, nut_speed_mps;
};

// The world's strides must be constant (one period); its plant needs the motor and screw
// layers (the limits come from them). Throws std::invalid_argument otherwise.
FloorResult tracking_floor(const world::SeaWorldParams& w, const FloorOptions& o = {});

// What following the floor's plan is worth to a causal controller: the plan's force as
// feed-forward plus a PD on the nut towards the plan's nut trajectory (measured nut position
// and speed, the current clipped at the drive's limit), timed by the world's true gait phase.
// It knows the wearer model the plan was made with and the true phase, so it is an oracle: it
// shows what planning the stride could buy, not a shipped law. `world` may differ from the
// plan's (another weight, varying strides): the plan is then wrong by that much.
struct PlanFollowerOptions {
  double bandwidth_radps = 60.0, damping = 0.7;  // the nut's closed loop about the plan
  double control_period_s = 0.001;
  int warmup_strides = 2, strides = 30;
};
struct PlanFollowerResult {
  double rms_m = 0.0, max_abs_m = 0.0;  // heel - the plan's reference (the wearer's gait at the plan's shift)
  double saturated_fraction = 0.0;      // of the ticks after warm-up with the current command at the limit
};
PlanFollowerResult follow_plan(const FloorResult& plan, const world::SeaWorldParams& world,
                               const PlanFollowerOptions& o = {});

// A subject's stride plan (controller.yaml reference.plan_file, stride_plan.hpp): the floor of
// `world` at reference shift 0 (the reference the law is given, timed by the learned phase) on
// o.limit_fill of the limits. Its heel minus the reference as `harmonics` Fourier terms, and the
// heel force along it in the laws' model `model` (eq. 4.2: a_4 d = d2z_h/dt2 - a_3 (z_t - z_h) + g:
// the wearer, the ground, the heel's damping) as 16 terms for the adaptive phase model's prior.
controller::StridePlanFile make_stride_plan(const world::SeaWorldParams& world, const laws::SeaModel& model,
                                            FloorOptions o, int harmonics);

}  // namespace talus::simrun
