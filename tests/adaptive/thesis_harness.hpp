#pragma once
// Closed-loop harness for the adaptive-law tests and study: the thesis plant eq. 4.1-4.2
// (RK4, force held over the control period), the Appendix C reference (ankle-angle Fourier
// series -> heel height, analytic derivatives to 4th order) and the Appendix C ground-reaction
// disturbance. Self-contained so the tests do not depend on other areas' libraries.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "talus/adaptive/backstepping_law.hpp"
#include "talus/adaptive/observer_design.hpp"

namespace talus::adaptive::harness {

// Appendix C line 52-56: theta(t) = sum a_i sin(b_i t / T + c_i) [deg].
inline constexpr double kRefCoef[8][3] = {
    {8.35192408763076, 6.28318530717959, -0.287282399914107}, {8.15947721476656, 12.5663706143592, 2.91530027740664},
    {3.82634954075085, 18.8495559215388, -1.49949814168228},  {2.34204670280517, 25.1327412287183, 1.9092269958901},
    {1.32196583064575, 37.6991118430775, 0.965047071329041},  {0.774592158255016, 31.4159265358979, -2.60032358777215},
    {0.799762580698992, 43.9822971502571, 2.05028627526183},  {0.51354382900698, 56.5486677646163, 1.3545651986108}};
// Appendix C line 46-48: stance ground reaction, sum d_i sin(e_i t_c / T + f_i) [Nm/kg].
inline constexpr double kGrfCoef[4][3] = {{0.466224305239823, 5.23598775598299, -0.041046266444951},
                                          {0.204665281262301, 20.943951023932, -2.72704287741529},
                                          {0.0801005769710066, 31.4159265358979, -2.02039314975654},
                                          {0.562893746515834, 10.471975511966, 2.89384616946423}};
inline constexpr double kHeelArm_m = 0.086;  // Appendix C line 108/133

inline HeelReference thesis_reference(double t, double stride_s) {
  double th[5] = {0, 0, 0, 0, 0};  // theta and derivatives [deg, deg/s^k]
  for (const auto& c : kRefCoef) {
    const double w = c[1] / stride_s, ph = w * t + c[2];
    const double sn = std::sin(ph), cs = std::cos(ph);
    th[0] += c[0] * sn;
    th[1] += c[0] * w * cs;
    th[2] -= c[0] * w * w * sn;
    th[3] -= c[0] * w * w * w * cs;
    th[4] += c[0] * w * w * w * w * sn;
  }
  const double k = M_PI / 180.0;
  const double f = th[0] * k, f1 = th[1] * k, f2 = th[2] * k, f3 = th[3] * k, f4 = th[4] * k;
  const double s = std::sin(f), c = std::cos(f);
  // d^k/dt^k sin(f(t)) (Faa di Bruno)
  const double y0 = s, y1 = c * f1, y2 = -s * f1 * f1 + c * f2, y3 = -c * f1 * f1 * f1 - 3 * s * f1 * f2 + c * f3,
               y4 = s * f1 * f1 * f1 * f1 - 6 * c * f1 * f1 * f2 - 3 * s * f2 * f2 - 4 * s * f1 * f3 + c * f4;
  return HeelReference{-kHeelArm_m * y0, -kHeelArm_m * y1, -kHeelArm_m * y2, -kHeelArm_m * y3, -kHeelArm_m * y4};
}

// Appendix C line 107-114 (grfconst = 1): stance for the first 60 % of each cycle, 10 N in swing.
inline double thesis_disturbance_n(double t, double stride_s, double weight_kg) {
  const double tc = std::fmod(t, stride_s);
  if (tc <= 0.6 * stride_s) {
    double sum = 0.0;
    for (const auto& c : kGrfCoef) sum += c[0] * std::sin(c[1] * tc / stride_s + c[2]);
    return weight_kg / -kHeelArm_m * sum;
  }
  return 10.0;
}

struct PlantState {
  double z1 = 0, v1 = 0, z2 = 0, v2 = 0;
};

// Eq. 4.1-4.2, one RK4 step with F held; d evaluated at the stage times.
inline PlantState rk4_step(const PlantModel& m, const PlantState& s, double F, double t, double dt,
                           const std::function<double(double)>& d) {
  auto f = [&](const PlantState& x, double tt) {
    const double spring = m.k_npm * (x.z1 - x.z2);
    return PlantState{x.v1, -m.g_mps2 + (F - spring) / m.m1_kg, x.v2, -m.g_mps2 + (spring + d(tt)) / m.m2_kg};
  };
  auto add = [](const PlantState& a, const PlantState& b, double h) {
    return PlantState{a.z1 + h * b.z1, a.v1 + h * b.v1, a.z2 + h * b.z2, a.v2 + h * b.v2};
  };
  const PlantState k1 = f(s, t), k2 = f(add(s, k1, dt / 2), t + dt / 2), k3 = f(add(s, k2, dt / 2), t + dt / 2),
                   k4 = f(add(s, k3, dt), t + dt);
  return PlantState{
      s.z1 + dt / 6 * (k1.z1 + 2 * k2.z1 + 2 * k3.z1 + k4.z1), s.v1 + dt / 6 * (k1.v1 + 2 * k2.v1 + 2 * k3.v1 + k4.v1),
      s.z2 + dt / 6 * (k1.z2 + 2 * k2.z2 + 2 * k3.z2 + k4.z2), s.v2 + dt / 6 * (k1.v2 + 2 * k2.v2 + 2 * k3.v2 + k4.v2)};
}

struct Scenario {
  double stride_s = 1.0;
  double weight_kg = 80.0;
  int cycles = 3;                             // Table 6.1: three gait cycles
  PlantState x0{};                            // Appendix C: all zero
  double force_limit_n = 0.0;                 // actuator saturation in the plant (0 = none)
  std::function<double(double)> disturbance;  // empty -> thesis GRF
  std::string csv_path;                       // empty -> no trace
  int csv_every = 10;
};

struct Metrics {
  bool faulted = false;
  AdaptiveFault reason = AdaptiveFault::None;
  double e_inf_m = 0;        // max |z_h - r| over all cycles (Table 7.1 "inf norm")
  double e_rms_last_m = 0;   // RMS over the last cycle
  double e_inf_last_m = 0;   // max |e| over the last cycle
  double e_inf_run_m = 0;    // max |e| after the start-up blend (t >= blend_time_s)
  double e_norm2_m = 0;      // MATLAB norm(Z) over one cycle at dt = 1e-5 samples (Table 7.1 "2 norm")
  double f_max_n = 0;        // max |F|
  double f_max_start_n = 0;  // max |F| in the first 0.05 s
  double f_rms_last_n = 0;
  double f_max_last_n = 0;    // max |F| over the last cycle
  double d_rms_n = 0;         // RMS of the true d over the last cycle
  double dhat_err_rms_n = 0;  // RMS of d_hat - d over the last cycle
  double dhat_rms_n = 0;
  double theta_drift = 0;  // |theta_hat(end) - theta_hat(0)|_inf
};

inline Metrics run_closed_loop(AdaptiveBacksteppingLaw& law, const Scenario& sc) {
  const PlantModel& pm = law.params().plant;
  const double dt = law.params().dt_s;
  auto dist = sc.disturbance ? sc.disturbance : std::function<double(double)>([&](double t) {
    return thesis_disturbance_n(t, sc.stride_s, sc.weight_kg);
  });
  const VecN th_start = law.theta_hat();
  const long n = static_cast<long>(std::llround(sc.cycles * sc.stride_s / dt));
  const long n_last = static_cast<long>(std::llround(sc.stride_s / dt));
  FILE* csv = sc.csv_path.empty() ? nullptr : std::fopen(sc.csv_path.c_str(), "w");
  if (csv) std::fprintf(csv, "t_s,r_m,zh_m,zt_m,e1_m,F_n,d_n,dhat_n,blend\n");
  PlantState x = sc.x0;
  Metrics mt;
  double se = 0, sf = 0, sd = 0, sde = 0, sdh = 0, se_all_cycle = 0;
  for (long i = 0; i < n; ++i) {
    const double t = i * dt;
    const HeelReference r = thesis_reference(t, sc.stride_s);
    const AdaptiveLawOutput o = law.step(SeaMeasurement{x.z1, x.v1, x.z2, x.v2}, r);
    if (o.fault) {
      mt.faulted = true;
      mt.reason = o.reason;
      break;
    }
    double F = o.force_n;
    if (sc.force_limit_n > 0) F = std::clamp(F, -sc.force_limit_n, sc.force_limit_n);
    const double e = x.z2 - r.z_m;  // error to the true reference (blend included in the cost)
    const double dtrue = dist(t);
    mt.e_inf_m = std::max(mt.e_inf_m, std::abs(e));
    if (t >= law.params().blend_time_s) mt.e_inf_run_m = std::max(mt.e_inf_run_m, std::abs(e));
    mt.f_max_n = std::max(mt.f_max_n, std::abs(F));
    if (t < 0.05) mt.f_max_start_n = std::max(mt.f_max_start_n, std::abs(F));
    if (i >= n - n_last) {
      mt.e_inf_last_m = std::max(mt.e_inf_last_m, std::abs(e));
      mt.f_max_last_n = std::max(mt.f_max_last_n, std::abs(F));
      se += e * e;
      sf += F * F;
      sd += dtrue * dtrue;
      sde += (o.d_hat_n - dtrue) * (o.d_hat_n - dtrue);
      sdh += o.d_hat_n * o.d_hat_n;
    }
    if (i < n_last) se_all_cycle += e * e;
    if (csv && i % sc.csv_every == 0)
      std::fprintf(csv, "%.6f,%.6e,%.6e,%.6e,%.6e,%.4f,%.4f,%.4f,%.3f\n", t, r.z_m, x.z2, x.z1, e, F, dtrue, o.d_hat_n,
                   o.blend);
    x = rk4_step(pm, x, F, t, dt, dist);
  }
  if (csv) std::fclose(csv);
  const double nl = static_cast<double>(n_last);
  mt.e_rms_last_m = std::sqrt(se / nl);
  mt.f_rms_last_n = std::sqrt(sf / nl);
  mt.d_rms_n = std::sqrt(sd / nl);
  mt.dhat_err_rms_n = std::sqrt(sde / nl);
  mt.dhat_rms_n = std::sqrt(sdh / nl);
  // Table 7.1's 2-norm: norm over the samples of one cycle at the thesis dt = 1e-5.
  mt.e_norm2_m = std::sqrt(se / nl * (sc.stride_s / 1e-5));
  mt.theta_drift = (law.theta_hat() - th_start).cwiseAbs().maxCoeff();
  return mt;
}

// An in-class disturbance d(t) = c + g1 sin(w[0] t + phi) and the observer state that starts on
// it: zeta(0) = M w(0) with M the Sylvester solution of M S = G M + l h^T and a4 d = h^T w
// (see make_exosystem), so the law's estimate is exact from t = 0. Sets p.zeta0.
struct InClassDisturbance {
  double c = -300.0, g1 = 250.0, phi = 0.7;  // [N], [N], [rad]
  std::vector<double> w;                     // [rad/s]
  double operator()(double t) const { return c + g1 * std::sin(w[0] * t + phi); }
};
inline InClassDisturbance start_observer_on_disturbance(AdaptiveLawParams& p, const ObserverPair& pr,
                                                        const std::vector<double>& w) {
  InClassDisturbance d;
  d.w = w;
  const Exosystem ex = make_exosystem(w);
  const Eigen::MatrixXd M = solve_sylvester(ex.S, Eigen::MatrixXd(pr.G), Eigen::VectorXd(pr.l) * ex.h.transpose());
  Eigen::VectorXd w0 = Eigen::VectorXd::Zero(pr.n);
  w0(0) = p.plant.a4() * d.c;
  w0(1) = p.plant.a4() * d.g1 * std::sin(d.phi);
  w0(2) = p.plant.a4() * d.g1 * std::cos(d.phi);
  const Eigen::VectorXd tau0 = M * w0;
  p.zeta0.assign(tau0.data(), tau0.data() + tau0.size());
  return d;
}

}  // namespace talus::adaptive::harness
