#include "talus/simrun/tracking_floor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "talus/adaptive/backstepping_law.hpp"
#include "talus/laws/force_to_current.hpp"
#include "talus/simrun/dense_qp.hpp"

namespace talus::simrun {
namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr double kMmPerM = 1e3;  // the programme's cost is in mm^2: well scaled for ADMM

// The screw's and motor's limits at the nut, from the plant's parameters.
struct NutLimits {
  double reflected_mass_kg, viscous1_n_s_per_m, viscous2_n_s_per_m;
  double coulomb_n;  // nut + motor Coulomb friction at the nut: the margin taken from both limits
  double force_limit_n, stall_force_n, emf_n_s_per_m;
};

NutLimits nut_limits(const sim::SeaPlantParams& p) {
  if (!p.layers.motor || !p.layers.screw)
    throw std::invalid_argument("tracking floor: the plant needs its motor and screw layers (the limits are theirs)");
  const double n = kTwoPi / p.screw.lead_m, eta = p.screw.efficiency;
  const double kt = p.motor.torque_constant_nm_per_a, R = p.motor.terminal_resistance_ohm;
  const double j = p.motor.rotor_inertia_kgm2 + p.screw.screw_inertia_kgm2 + p.screw.coupling_inertia_kgm2;
  NutLimits l{};
  l.reflected_mass_kg = eta * j * n * n;
  // Coulomb friction (nut, and the motor's through the screw) only takes from the force budget:
  // its sign follows the speed, which would make the programme non-convex.
  double& coulomb = l.coulomb_n;  // 0 without the friction layer
  if (p.layers.friction) {
    coulomb = p.friction.transmission_coulomb_n + eta * n * p.friction.motor_coulomb_nm;
    l.viscous1_n_s_per_m =
        p.friction.transmission_viscous_n_per_mps + eta * n * n * p.friction.motor_viscous_nm_per_radps;
    l.viscous2_n_s_per_m = p.friction.heel_viscous_n_per_mps;
  }
  // eq. 3.1: F = eta n kt i. Steady armature U = R i + kt n v1, so the bus voltage allows
  // |F + eta n^2 kt^2 v1 / R| <= eta n kt U / R (the motor's torque-speed line at the nut).
  l.force_limit_n = eta * n * kt * p.drive.current_limit_a - coulomb;
  l.stall_force_n = eta * n * kt * p.drive.bus_voltage_v / R - coulomb;
  l.emf_n_s_per_m = eta * n * n * kt * kt / R;
  if (l.force_limit_n <= 0.0) throw std::invalid_argument("tracking floor: friction takes the whole current limit");
  return l;
}

using Mat4 = Eigen::Matrix4d;
using Vec4 = Eigen::Vector4d;
using Aug = Eigen::Matrix<double, 4, 6>;  // [Phi | Gamma | gamma]: the affine map of one grid step

// ds/dt = A(t) s + b F + c(t), s = (x1, v1, x2, v2), at time t of the stride.
struct StrideModel {
  const world::SeaWorld& w;
  const sim::SeaPlantParams& p;
  NutLimits l;
  double period_s;

  void terms(double t, Mat4& A, Vec4& b, Vec4& c) const {
    const double phase = std::fmod(t / period_s, 1.0);
    const auto z = w.wearer_impedance(phase);
    const auto u = w.wearer_gait(phase);
    const double M = p.transmission_mass_kg + l.reflected_mass_kg, m2 = p.heel_mass_kg;
    const double k = p.spring_stiffness_n_per_m, g = p.gravity_mps2;
    A.setZero();
    A(0, 1) = 1.0;
    A(1, 0) = -k / M;
    A(1, 1) = -l.viscous1_n_s_per_m / M;
    A(1, 2) = k / M;
    A(2, 3) = 1.0;
    A(3, 0) = k / m2;
    A(3, 2) = -(k + z.stiffness_npm) / m2;
    A(3, 3) = -(l.viscous2_n_s_per_m + z.damping_nspm) / m2;
    b << 0.0, 1.0 / M, 0.0, 0.0;
    c << 0.0, -p.transmission_mass_kg * g / M, 0.0,
        (-m2 * g + w.ground_load_n(phase) + z.stiffness_npm * u.z_m + z.damping_nspm * u.dz_mps) / m2;
  }

  Aug derivative(double t, const Aug& y) const {
    Mat4 A;
    Vec4 b, c;
    terms(t, A, b, c);
    Aug d = A * y;
    d.col(4) += b;
    d.col(5) += c;
    return d;
  }

  // RK4 over [t0, t0 + h] from the identity map.
  Aug step_map(double t0, double h, int substeps) const {
    Aug y = Aug::Zero();
    y.leftCols<4>().setIdentity();
    const double dt = h / substeps;
    for (int i = 0; i < substeps; ++i) {
      const double t = t0 + i * dt;
      const Aug k1 = derivative(t, y);
      const Aug k2 = derivative(t + dt / 2, y + dt / 2 * k1);
      const Aug k3 = derivative(t + dt / 2, y + dt / 2 * k2);
      const Aug k4 = derivative(t + dt, y + dt * k3);
      y += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return y;
  }
};

}  // namespace

FloorResult tracking_floor(const world::SeaWorldParams& wp, const FloorOptions& o) {
  if (wp.strides.periods_s.size() != 1 || !wp.strides.repeat)
    throw std::invalid_argument("tracking floor: the strides must be constant (one period)");
  const double T = wp.strides.periods_s[0];
  if (!(T > 0.0) || !(o.step_s > 0.0) || o.substeps < 1 || o.shift_step_s <= 0.0 || o.shift_max_s < o.shift_min_s ||
      !(o.limit_fill > 0.0 && o.limit_fill <= 1.0) || !(o.unsaturated_margin >= 0.0 && o.unsaturated_margin < 1.0))
    throw std::invalid_argument("tracking floor: bad period, grid or shift range");
  const world::SeaWorld w(wp);
  const auto& p = wp.sim.plant;
  const StrideModel model{w, p, nut_limits(p), T};
  const NutLimits& l = model.l;
  const int N = std::max(8, static_cast<int>(std::lround(T / o.step_s)));
  const double h = T / N;

  // Pass 1: the stride's map s_N = Phi s_0 + S F + r, and the periodic start s_0 = P0 F + p0.
  std::vector<Aug> maps(static_cast<std::size_t>(N));
  Mat4 Phi = Mat4::Identity();
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(4, N);
  Vec4 r = Vec4::Zero();
  for (int k = 0; k < N; ++k) {
    const Aug& m = maps[static_cast<std::size_t>(k)] = model.step_map(k * h, h, o.substeps);
    const Mat4 Ak = m.leftCols<4>();
    Phi = Ak * Phi;
    S = Ak * S;
    S.col(k) += m.col(4);
    r = Ak * r + m.col(5);
  }
  // A periodic state exists when something anchors the heel to the ground (the wearer, or an
  // extra heel impedance); the orthosis alone drifts as one body and has none.
  const Eigen::PartialPivLU<Mat4> periodic(Mat4::Identity() - Phi);
  if (!(periodic.rcond() > 1e-12))
    throw std::invalid_argument(
        "tracking floor: no periodic state (nothing holds the heel: the world needs its wearer layer or a heel "
        "impedance)");
  Eigen::MatrixXd M = periodic.solve(S);
  Vec4 s = periodic.solve(r);

  // Pass 2: every grid state as an affine function of the forces; keep heel and nut speed.
  Eigen::MatrixXd G(N, N), V(N + 1, N), X(N, N);
  Eigen::VectorXd heel0(N), v0(N + 1), x0(N);
  for (int k = 0; k < N; ++k) {
    G.row(k) = M.row(2);
    heel0(k) = s(2);
    V.row(k) = M.row(1);
    v0(k) = s(1);
    X.row(k) = M.row(0);
    x0(k) = s(0);
    const Aug& m = maps[static_cast<std::size_t>(k)];
    const Mat4 Ak = m.leftCols<4>();
    M = Ak * M;
    M.col(k) += m.col(4);
    s = Ak * s + m.col(5);
  }
  V.row(N) = M.row(1);
  v0(N) = s(1);
  const Eigen::MatrixXd Vmid = 0.5 * (V.topRows(N) + V.bottomRows(N));
  const Eigen::VectorXd vmid0 = 0.5 * (v0.head(N) + v0.tail(N));

  // The programme in x = F / F_max, cost = mean square heel error in mm^2.
  const double scale = kMmPerM / std::sqrt(static_cast<double>(N));
  const Eigen::MatrixXd Gs = scale * l.force_limit_n * G;
  Eigen::MatrixXd Pq = 2.0 * Gs.transpose() * Gs;
  Pq.diagonal().array() += 1e-9 * Pq.diagonal().mean();  // a whisper of force cost: unique optimum
  Eigen::MatrixXd A(2 * N, N);
  A.topRows(N).setIdentity();
  A.bottomRows(N) = (l.force_limit_n / l.stall_force_n) * l.emf_n_s_per_m * Vmid;
  A.bottomRows(N).diagonal().array() += l.force_limit_n / l.stall_force_n;
  // Both limits scaled by `fill` (1: the actuator's; < 1: held inside them).
  const Eigen::VectorXd emf0 = l.emf_n_s_per_m * vmid0 / l.stall_force_n;
  auto bounds = [&](double fill) {
    std::pair<Eigen::VectorXd, Eigen::VectorXd> b{Eigen::VectorXd(2 * N), Eigen::VectorXd(2 * N)};
    b.first.head(N).setConstant(-fill);
    b.second.head(N).setConstant(fill);
    b.first.tail(N) = -fill - emf0.array();
    b.second.tail(N) = fill - emf0.array();
    return b;
  };
  DenseQpSettings qs;
  qs.max_iterations = o.max_iterations;
  auto [lo, hi] = bounds(o.limit_fill);
  DenseQp qp(Pq, A, lo, hi, qs);

  auto reference = [&](double shift_s) {
    Eigen::VectorXd z(N);
    for (int k = 0; k < N; ++k) {
      double ph = std::fmod((k * h + shift_s) / T, 1.0);
      if (ph < 0.0) ph += 1.0;
      z(k) = w.wearer_gait(ph).z_m;
    }
    return z;
  };
  FloorResult res;
  res.period_s = T;
  res.limit_fill = o.limit_fill;
  res.force_limit_n = l.force_limit_n;
  res.stall_force_n = l.stall_force_n;
  res.emf_n_s_per_m = l.emf_n_s_per_m;
  res.converged = true;
  res.rms_vs_gait_m = std::numeric_limits<double>::quiet_NaN();  // unless shift 0 is searched
  DenseQpResult best, warm;
  double best_cost = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_ref;
  const int shifts = static_cast<int>(std::floor((o.shift_max_s - o.shift_min_s) / o.shift_step_s + 1e-9)) + 1;
  for (int i = 0; i < shifts; ++i) {
    const double shift = o.shift_min_s + i * o.shift_step_s;
    const Eigen::VectorXd z = reference(shift);
    const Eigen::VectorXd hs = scale * (heel0 - z);
    warm = qp.solve(2.0 * Gs.transpose() * hs, warm.x.size() ? &warm : nullptr);
    res.iterations += warm.iterations;
    res.converged = res.converged && warm.converged;
    const double cost = (Gs * warm.x + hs).squaredNorm();
    if (std::abs(shift) < 0.5 * o.shift_step_s) res.rms_vs_gait_m = std::sqrt(cost) / kMmPerM;
    if (cost < best_cost) {
      best_cost = cost;
      best = warm;
      res.shift_s = shift;
      best_ref = z;
    }
  }

  {
    // The best that never reaches either limit, at the best shift: what tracking costs a law
    // that keeps out of saturation.
    auto [lo_in, hi_in] = bounds(o.limit_fill * (1.0 - o.unsaturated_margin));
    qp.set_bounds(lo_in, hi_in);
    const Eigen::VectorXd hs = scale * (heel0 - best_ref);
    const DenseQpResult inside = qp.solve(2.0 * Gs.transpose() * hs, &best);
    res.iterations += inside.iterations;
    res.converged = res.converged && inside.converged;
    res.rms_unsaturated_m = (Gs * inside.x + hs).norm() / kMmPerM;
  }
  const Eigen::VectorXd F = l.force_limit_n * best.x.cwiseMax(-o.limit_fill).cwiseMin(o.limit_fill);
  const Eigen::VectorXd heel = G * F + heel0, vmid = Vmid * F + vmid0;
  const Eigen::VectorXd e = heel - best_ref;
  res.rms_m = std::sqrt(e.squaredNorm() / N);
  res.max_abs_m = e.lpNorm<Eigen::Infinity>();
  int at_force = 0, at_voltage = 0, at_either = 0;
  for (int k = 0; k < N; ++k) {
    const bool f = std::abs(F(k)) >= 0.995 * o.limit_fill * l.force_limit_n;
    const bool v = std::abs(F(k) + l.emf_n_s_per_m * vmid(k)) >= 0.995 * o.limit_fill * l.stall_force_n;
    at_force += f;
    at_voltage += v;
    at_either += f || v;
    if (f || v) res.limit_by_tenth[static_cast<std::size_t>(std::min(9, 10 * k / N))] += 1.0 / N;
  }
  res.force_limit_fraction = static_cast<double>(at_force) / N;
  res.voltage_limit_fraction = static_cast<double>(at_voltage) / N;
  res.limit_fraction = static_cast<double>(at_either) / N;
  for (int k = 0; k < N; ++k) {
    res.t_s.push_back(k * h);
    res.reference_m.push_back(best_ref(k));
    res.heel_m.push_back(heel(k));
    res.force_n.push_back(F(k));
    res.nut_speed_mps.push_back(V.row(k).dot(F) + v0(k));
    res.nut_m.push_back(X.row(k).dot(F) + x0(k));
  }
  return res;
}

PlanFollowerResult follow_plan(const FloorResult& plan, const world::SeaWorldParams& wp, const PlanFollowerOptions& o) {
  const std::size_t N = plan.force_n.size();
  if (N < 2 || plan.nut_m.size() != N || plan.nut_speed_mps.size() != N)
    throw std::invalid_argument("plan follower: the plan is empty");
  world::SeaWorld w(wp);
  const auto& p = wp.sim.plant;
  const NutLimits l = nut_limits(p);
  // Force -> current by eq. 3.1 (driving efficiency), clipped at the drive's limit.
  laws::ForceToCurrentParams to_current;
  to_current.lead_m = p.screw.lead_m;
  to_current.efficiency = p.screw.efficiency;
  to_current.torque_constant_nm_per_a = p.motor.torque_constant_nm_per_a;
  to_current.current_limit_a = p.drive.current_limit_a;
  const double M = p.transmission_mass_kg + l.reflected_mass_kg;
  const double kp = M * o.bandwidth_radps * o.bandwidth_radps, kd = 2.0 * o.damping * o.bandwidth_radps * M;
  const double dt = o.control_period_s;
  PlanFollowerResult r;
  double sum2 = 0.0;
  long counted = 0, saturated = 0;
  while (w.gait().stride_index < o.warmup_strides + o.strides) {
    const auto g = w.gait();
    // The plan at this phase (linear between grid points; the grid wraps with the stride).
    const double x = g.phase * static_cast<double>(N);
    const std::size_t k0 = static_cast<std::size_t>(x) % N, k1 = (k0 + 1) % N;
    const double a = x - std::floor(x);
    auto at = [&](const std::vector<double>& v) { return (1.0 - a) * v[k0] + a * v[k1]; };
    const sim::SeaSensorFrame& f = w.sample(dt);
    const double v1 = f.transmission_velocity_mps;
    const double force =
        at(plan.force_n) + kp * (at(plan.nut_m) - f.transmission_position_m) + kd * (at(plan.nut_speed_mps) - v1);
    // Give back the Coulomb friction the plan took from its force budget, along the nut's speed.
    const laws::CurrentCommand i = laws::force_to_current(force + l.coulomb_n * (v1 > 0.0   ? 1.0
                                                                                 : v1 < 0.0 ? -1.0
                                                                                            : 0.0),
                                                          to_current);
    if (g.stride_index >= o.warmup_strides) {
      double ph = std::fmod(g.phase + plan.shift_s / g.period_s, 1.0);
      if (ph < 0.0) ph += 1.0;
      const double e = w.truth().x2_m - w.wearer_gait(ph).z_m;
      sum2 += e * e;
      r.max_abs_m = std::max(r.max_abs_m, std::abs(e));
      saturated += i.saturated;
      ++counted;
    }
    w.step(i.current_a, dt);
  }
  r.rms_m = counted > 0 ? std::sqrt(sum2 / static_cast<double>(counted)) : 0.0;
  r.saturated_fraction = counted > 0 ? static_cast<double>(saturated) / static_cast<double>(counted) : 0.0;
  return r;
}

controller::StridePlanFile make_stride_plan(const world::SeaWorldParams& world, const laws::SeaModel& model,
                                            FloorOptions o, int harmonics) {
  o.shift_min_s = o.shift_max_s = 0.0;
  const FloorResult floor = tracking_floor(world, o);
  const int n = static_cast<int>(floor.heel_m.size());
  auto fit = [&](const std::vector<double>& v, int J) {
    laws::StridePlan p;
    if (!laws::fit_stride_plan(p, v.data(), n, J))
      throw std::invalid_argument("stride plan: cannot fit " + std::to_string(J) + " harmonics to " +
                                  std::to_string(n) + " samples of the stride");
    p.enabled = true;
    p.period_s = floor.period_s;
    return p;
  };
  std::vector<double> offset(floor.heel_m.size()), a4d(floor.heel_m.size());
  for (std::size_t k = 0; k < offset.size(); ++k) offset[k] = floor.heel_m[k] - floor.reference_m[k];
  controller::StridePlanFile plan;
  plan.heel = fit(offset, harmonics);
  plan.weight_kg = world.disturbance.weight_kg;
  plan.limit_fill = o.limit_fill;
  plan.rms_vs_reference_m = floor.rms_m;
  // The heel's acceleration from its own series (the grid's samples are its positions).
  const laws::StridePlan heel = fit(floor.heel_m, harmonics);
  const double a3 = model.k_npm / model.m2_kg;
  for (int k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const double acc = laws::stride_plan_offset(heel, static_cast<double>(k) / n, floor.period_s).d2z_mps2;
    a4d[i] = acc - a3 * (floor.nut_m[i] - floor.heel_m[i]) + model.g_mps2;
  }
  const laws::StridePlan d = fit(a4d, adaptive::kMaxPhaseHarmonics);
  plan.heel_force_mps2.assign(d.coefficients, d.coefficients + 2 * adaptive::kMaxPhaseHarmonics + 1);
  return plan;
}

}  // namespace talus::simrun
