// The tracking floor (issue 18 item 3; talus/simrun/tracking_floor.hpp) and its dense QP
// solver: the solver against programmes with known optima, the floor against the limits it
// claims, against a plant with no limits, and played back into the plant it models.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "talus/simrun/dense_qp.hpp"
#include "talus/simrun/run.hpp"
#include "talus/simrun/run_config.hpp"
#include "talus/simrun/tables.hpp"
#include "talus/simrun/tracking_floor.hpp"

using namespace talus::simrun;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// Table 7.3's subject 2 world (58 kg, 0.67 Hz, wearer), as talus-sim --table 7.3 builds it.
talus::world::SeaWorldParams subject2_world() {
  Table73Options o;
  apply_controller_file(std::string(TALUS_SOURCE_DIR) + "/config/controller.yaml", o.base);
  o.base.world.grf_scale = 1.0;
  return world_params(table73_config(o, 58.0, 0.67, talus::msg::LAW_PID));
}
}  // namespace

TEST(DenseQp, FindsTheOptimumOnAnActiveConstraint) {
  // min (x - 2)^2 + (y - 1)^2 subject to x + y <= 1, |x|, |y| <= 10: the optimum is (1, 0).
  Eigen::MatrixXd P = 2.0 * Eigen::MatrixXd::Identity(2, 2), A(3, 2);
  A << 1, 1, 1, 0, 0, 1;
  Eigen::VectorXd q(2), l(3), u(3);
  q << -4, -2;
  l << -kInf, -10, -10;
  u << 1, 10, 10;
  DenseQp qp(P, A, l, u);
  const auto r = qp.solve(q);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.x(0), 1.0, 1e-4);
  EXPECT_NEAR(r.x(1), 0.0, 1e-4);
  EXPECT_NEAR(r.y(0), 2.0, 1e-3);  // the constraint's multiplier: grad = -(2(x-2), 2(y-1)) = (2, 2)
  // An optimum far outside the box: only a bound is active (warm-started from the first solve).
  q << -4, 40;
  const auto r2 = qp.solve(q, &r);
  ASSERT_TRUE(r2.converged);
  EXPECT_NEAR(r2.x(1), -10.0, 1e-4);  // y pinned at its bound, x = min(2, 1 - y) = 2
  EXPECT_NEAR(r2.x(0), 2.0, 1e-4);
}

TEST(DenseQp, RejectsMismatchedSizesAndCrossedBounds) {
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(2, 2), A = Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd l(2), u(2);
  l << 0, 1;
  u << 1, 0;
  EXPECT_THROW(DenseQp(P, A, l, u), std::invalid_argument);
  EXPECT_THROW(DenseQp(P, Eigen::MatrixXd::Identity(3, 2), l, u), std::invalid_argument);
}

TEST(TrackingFloor, WithoutActuatorLimitsTheHeelFollowsTheGait) {
  auto w = subject2_world();
  w.sim.plant.drive.current_limit_a = 1e4;
  w.sim.plant.drive.bus_voltage_v = 1e6;
  FloorOptions o;
  o.shift_min_s = o.shift_max_s = 0.0;
  const FloorResult f = tracking_floor(w, o);
  ASSERT_TRUE(f.converged);
  EXPECT_LT(f.rms_m, 0.02e-3) << "an unlimited actuator tracks the periodic gait exactly";
  EXPECT_EQ(f.limit_fraction, 0.0);
}

// Two reference timings, the wearer's own and the best of talus-sim's search (+30 ms): a test
// need not repeat the whole search.
FloorOptions two_shifts() {
  FloorOptions o;
  o.shift_min_s = 0.0;
  o.shift_max_s = o.shift_step_s = 0.03;
  return o;
}

TEST(TrackingFloor, RefusesAWorldWithoutAPeriodicState) {
  // The orthosis alone (no wearer) drifts as one body: no periodic solution to be the floor of.
  auto w = subject2_world();
  w.sim.plant.layers.wearer = false;
  try {
    tracking_floor(w, two_shifts());
    ADD_FAILURE() << "a floor without a periodic state";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no periodic state"), std::string::npos) << e.what();
  }
  auto varying = subject2_world();
  varying.strides = talus::gait::varying_strides(1.5, 0.05, 10, 1);
  EXPECT_THROW(tracking_floor(varying), std::invalid_argument);
}

TEST(TrackingFloor, StaysInsideTheLimitsItReports) {
  const auto w = subject2_world();
  const FloorResult f = tracking_floor(w, two_shifts());
  ASSERT_TRUE(f.converged);
  // 5 A through eq. 3.1 less Coulomb friction; the RE 40's torque-speed line at 24 V.
  EXPECT_NEAR(f.force_limit_n, 427.0 - 13.7, 1.0);
  EXPECT_NEAR(f.emf_n_s_per_m, 25557.0, 10.0);
  const std::size_t n = f.force_n.size();
  ASSERT_EQ(n, static_cast<std::size_t>(std::lround(1.0 / 0.67 / 0.002)));
  for (std::size_t k = 0; k < n; ++k) {
    ASSERT_LE(std::abs(f.force_n[k]), f.force_limit_n * (1 + 1e-6)) << "tick " << k;
    const double v = 0.5 * (f.nut_speed_mps[k] + f.nut_speed_mps[(k + 1) % n]);
    ASSERT_LE(std::abs(f.force_n[k] + f.emf_n_s_per_m * v), f.stall_force_n * (1 + 1e-3)) << "tick " << k;
  }
  EXPECT_GT(f.rms_m, 0.1e-3) << "the shipped actuator cannot follow push-off exactly";
  EXPECT_LE(f.rms_m, f.rms_vs_gait_m + 1e-9) << "the best shift is at least as good as none";
  EXPECT_GE(f.rms_unsaturated_m, f.rms_m - 1e-9) << "tighter limits cannot track better";
}

TEST(TrackingFloor, ItsForcePlayedIntoThePlantWalksItsHeel) {
  // The floor's model is the plant's with the nonlinear parts bounded. Its force profile, played
  // open loop as motor current into the plant it models (RK4 at 100 kHz, motor, current loop,
  // screw efficiencies, friction, end stops; the wearer), must walk the heel where the floor
  // says it goes, or the floor is a floor of some other machine.
  const auto wp = subject2_world();
  const FloorResult f = tracking_floor(wp, two_shifts());
  ASSERT_TRUE(f.converged);
  talus::world::SeaWorld w(wp);
  const auto& p = wp.sim.plant;
  const double n = 2 * M_PI / p.screw.lead_m, per_amp = p.screw.efficiency * n * p.motor.torque_constant_nm_per_a;
  const double coulomb = p.friction.transmission_coulomb_n + p.screw.efficiency * n * p.friction.motor_coulomb_nm;
  const std::size_t N = f.force_n.size();
  const double h = f.period_s / static_cast<double>(N);
  const int strides = 10;
  double sum_dev2 = 0.0, sum_err2 = 0.0;
  int count = 0;
  for (int s = 0; s < strides; ++s) {
    for (std::size_t k = 0; k < N; ++k) {
      if (s == strides - 1) {
        const double dev = w.truth().x2_m - f.heel_m[k], err = w.truth().x2_m - f.reference_m[k];
        sum_dev2 += dev * dev;
        sum_err2 += err * err;
        ++count;
      }
      // Coulomb friction is the force budget's margin in the floor: give it back along the speed.
      const double v = f.nut_speed_mps[k];
      const double i = (f.force_n[k] + coulomb * (v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0)) / per_amp;
      w.step(i, h);
    }
  }
  const double dev = std::sqrt(sum_dev2 / count), err = std::sqrt(sum_err2 / count);
  std::printf("floor %.3f mm; played back: heel vs the floor's heel %.3f mm, vs the reference %.3f mm\n", f.rms_m * 1e3,
              dev * 1e3, err * 1e3);
  // Measured 0.79 mm: the floor's model has one efficiency for driving and back-driving, a
  // current that follows its command at once, and Coulomb friction as a margin.
  EXPECT_LT(dev, 1.0e-3);
  // And so a law that knew the wearer could reach the thesis's treadmill result on this plant:
  // the floor's own force, open loop, is within 2x the thesis's 0.89 mm (measured 0.93 mm).
  EXPECT_LT(err, 2 * 0.89e-3);
}

TEST(TrackingFloor, FollowingThePlanReachesTheFloor) {
  // The plan followed by a causal loop on the measured nut (noise, quantisation, the ch. 5
  // velocity estimate), timed by the true phase: within 1.5x the floor and inside 2x the
  // thesis's treadmill result. What planning the stride could buy the laws (an oracle: the plan
  // knows the wearer model the world runs).
  const auto wp = subject2_world();
  const FloorResult f = tracking_floor(wp, two_shifts());
  PlanFollowerOptions o;
  o.strides = 8;
  const PlanFollowerResult r = follow_plan(f, wp, o);
  std::printf("floor %.3f mm; plan follower %.3f mm, %.1f %% saturated\n", f.rms_m * 1e3, r.rms_m * 1e3,
              100 * r.saturated_fraction);
  EXPECT_LT(r.rms_m, 1.5 * f.rms_m);
  EXPECT_LT(r.rms_m, 2 * 0.89e-3);
}

TEST(TrackingFloor, APlanForAnotherWearerStillTracksWithinTwiceTheThesis) {
  // The plan for subject 2 (58 kg, the literature's impedance per kg) on wearers it does not
  // know: Table 7.3's subject 1 (68 kg) and a 48 kg subject (the wearer's impedance and the
  // ground load 17 % off), and joints 30 % softer and stiffer than the literature's.
  const auto plan_world = subject2_world();
  const FloorResult f = tracking_floor(plan_world, two_shifts());
  PlanFollowerOptions o;
  o.strides = 8;
  struct Wearer {
    double kg, impedance_scale;
  };
  for (const Wearer v : {Wearer{68.0, 1.0}, Wearer{48.0, 1.0}, Wearer{58.0, 0.7}, Wearer{58.0, 1.3}}) {
    auto wp = plan_world;
    wp.disturbance.weight_kg = v.kg;
    auto& a = wp.sim.wearer.ankle;
    for (double* x : {&a.heel_strike_stiffness_nm_per_rad_per_kg, &a.stance_stiffness_nm_per_rad_per_kg,
                      &a.swing_stiffness_nm_per_rad_per_kg, &a.heel_strike_damping_nms_per_rad_per_kg,
                      &a.stance_damping_nms_per_rad_per_kg, &a.swing_damping_nms_per_rad_per_kg})
      *x *= v.impedance_scale;
    const PlanFollowerResult r = follow_plan(f, wp, o);
    std::printf("plan for 58 kg on %.0f kg, impedance x%.1f: %.3f mm, %.1f %% saturated\n", v.kg, v.impedance_scale,
                r.rms_m * 1e3, 100 * r.saturated_fraction);
    EXPECT_LT(r.rms_m, 2 * 0.89e-3) << v.kg << " kg, impedance x" << v.impedance_scale;
  }
}

TEST(TrackingFloor, APlanWithHeadroomTracksWithinTwiceTheThesisAndBarelySaturates) {
  // Planned on 75 % of both limits, the follower has room to correct: the two Table 7.3 targets
  // the laws miss (within 2x the thesis, under 5 % saturation) are met together on this
  // actuator, with the right weight and 17 % off. Measured (fill 0.8): 1.02 / 0.99 mm, 4.6 / 4.4 %.
  const auto plan_world = subject2_world();
  FloorOptions fo = two_shifts();
  fo.limit_fill = 0.75;
  const FloorResult f = tracking_floor(plan_world, fo);
  ASSERT_TRUE(f.converged);
  PlanFollowerOptions o;
  o.strides = 8;
  for (double kg : {58.0, 68.0}) {
    auto wp = plan_world;
    wp.disturbance.weight_kg = kg;
    const PlanFollowerResult r = follow_plan(f, wp, o);
    std::printf("plan on 75 %% of the limits, %.0f kg: %.3f mm, %.1f %% saturated\n", kg, r.rms_m * 1e3,
                100 * r.saturated_fraction);
    EXPECT_LT(r.rms_m, 2 * 0.89e-3) << kg << " kg";
    EXPECT_LT(r.saturated_fraction, 0.05) << kg << " kg";
  }
}
