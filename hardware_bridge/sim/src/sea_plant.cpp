#include "talus/sim/sea_plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace talus::sim {

namespace {
constexpr double kTwoPi = 6.283185307179586;
enum : std::size_t { X1, V1, X2, V2, I, Z, WIN, WD, ED };

// One-sided contact: pen > 0 is penetration, rate its time derivative. Returns the
// (non-negative, pushing-out) contact force; adds stored energy / dissipated power.
double contact(double pen, double rate, const EndStopParams& s, double* stored, double* diss) {
  if (pen <= 0.0) return 0.0;
  const double f = std::max(0.0, s.stiffness_n_per_m * pen + s.damping_n_s_per_m * rate);
  if (stored) *stored += 0.5 * s.stiffness_n_per_m * pen * pen;
  // Power into the mass is -f*rate, elastic storage rate k*pen*rate: the rest is lost.
  if (diss) *diss += (f - s.stiffness_n_per_m * pen) * rate;
  return f;
}
}  // namespace

struct SeaPlant::Eval {
  Vec dy{};
  double a1 = 0.0, a2 = 0.0;
  double actuator_force_n = 0.0;
  double motor_torque_nm = 0.0;
  double current_a = 0.0;
  double current_ref_a = 0.0;
  double voltage_v = 0.0;
  bool saturated = false;
  double heel_stop_n = 0.0;
  double nut_stop_n = 0.0;
};

SeaPlant::SeaPlant(const SeaPlantParams& params, const SeaState& initial) : p_(params) {
  if (const char* err = validate(p_); *err) throw std::invalid_argument(err);
  n_ = kTwoPi / p_.screw.lead_m;
  j_total_ = 0.0;
  if (p_.layers.motor) j_total_ += p_.motor.rotor_inertia_kgm2;
  if (p_.layers.screw) j_total_ += p_.screw.screw_inertia_kgm2 + p_.screw.coupling_inertia_kgm2;
  const double wc = kTwoPi * p_.drive.current_loop_bandwidth_hz;
  // Pole-zero cancellation of the armature pole R/L: closed loop i/i_ref = wc/(s + wc).
  kp_v_per_a_ = p_.motor.terminal_inductance_h * wc;
  ki_v_per_as_ = p_.motor.terminal_resistance_ohm * wc;
  reset(initial);
}

SeaState SeaPlant::hanging_rest_state(double x1_m) const {
  SeaState s;
  s.x1_m = x1_m;
  s.x2_m = x1_m - p_.heel_mass_kg * p_.gravity_mps2 / p_.spring_stiffness_n_per_m;
  return s;
}

SeaPlant::Vec SeaPlant::pack(const SeaState& s) {
  return {s.x1_m,
          s.v1_mps,
          s.x2_m,
          s.v2_mps,
          s.current_a,
          s.current_integral_as,
          s.work_input_j,
          s.work_disturbance_j,
          s.energy_dissipated_j};
}

void SeaPlant::unpack(const Vec& y, SeaState& s) {
  s.x1_m = y[X1];
  s.v1_mps = y[V1];
  s.x2_m = y[X2];
  s.v2_mps = y[V2];
  s.current_a = y[I];
  s.current_integral_as = y[Z];
  s.work_input_j = y[WIN];
  s.work_disturbance_j = y[WD];
  s.energy_dissipated_j = y[ED];
}

double SeaPlant::stored_energy(const Vec& y) const {
  const double m1 = p_.transmission_mass_kg, m2 = p_.heel_mass_kg;
  const double defl = y[X1] - y[X2];
  double e = 0.5 * (m1 + j_total_ * n_ * n_) * y[V1] * y[V1] + 0.5 * m2 * y[V2] * y[V2];
  e += 0.5 * p_.spring_stiffness_n_per_m * defl * defl;
  e += (m1 * y[X1] + m2 * y[X2]) * p_.gravity_mps2;
  if (p_.layers.motor) e += 0.5 * p_.motor.terminal_inductance_h * y[I] * y[I];
  if (p_.layers.end_stops) {
    const auto& s = p_.end_stops;
    contact(s.heel_min_m - y[X2], 0.0, s, &e, nullptr);
    contact(y[X2] - s.heel_max_m, 0.0, s, &e, nullptr);
    contact(s.transmission_min_m - y[X1], 0.0, s, &e, nullptr);
    contact(y[X1] - s.transmission_max_m, 0.0, s, &e, nullptr);
  }
  return e;
}

void SeaPlant::derivative(const Vec& y, const SeaInput& in, Eval& out) const {
  const double m1 = p_.transmission_mass_kg, m2 = p_.heel_mass_kg, g = p_.gravity_mps2;
  const double x1 = y[X1], v1 = y[V1], x2 = y[X2], v2 = y[V2];
  const bool screw = p_.layers.screw, motor = p_.layers.motor;
  const double vs = p_.friction.coulomb_smoothing_mps;
  double diss = 0.0;
  out = Eval{};

  // Thesis eq. 4.1-4.2 without the actuator term.
  const double spring = p_.spring_stiffness_n_per_m * (x1 - x2);
  double f1 = -m1 * g - spring;
  double f2 = -m2 * g + spring + in.disturbance_n;

  if (p_.layers.friction) {
    const auto& f = p_.friction;
    const double ff1 = f.transmission_viscous_n_per_mps * v1 + f.transmission_coulomb_n * std::tanh(v1 / vs);
    const double ff2 = f.heel_viscous_n_per_mps * v2 + f.heel_coulomb_n * std::tanh(v2 / vs);
    f1 -= ff1;
    f2 -= ff2;
    diss += ff1 * v1 + ff2 * v2;
  }
  if (p_.layers.end_stops) {
    const auto& s = p_.end_stops;
    out.heel_stop_n =
        contact(s.heel_min_m - x2, -v2, s, nullptr, &diss) - contact(x2 - s.heel_max_m, v2, s, nullptr, &diss);
    out.nut_stop_n = contact(s.transmission_min_m - x1, -v1, s, nullptr, &diss) -
                     contact(x1 - s.transmission_max_m, v1, s, nullptr, &diss);
    f1 += out.nut_stop_n;
    f2 += out.heel_stop_n;
  }

  const double omega = n_ * v1;
  const double eta_fwd = screw ? p_.screw.efficiency : 1.0;
  double p_in = 0.0;
  bool torque_path = true;
  double torque = 0.0;  // motor-side torque into the screw, before inertia: T_m - T_f
  double force_direct = 0.0;

  if (motor) {
    const auto& m = p_.motor;
    double i_ref = p_.input_mode == SeaInputMode::Force
                       ? in.force_cmd_n / (m.torque_constant_nm_per_a * n_ * eta_fwd)  // eq. 3.1
                       : in.current_cmd_a;
    i_ref = std::clamp(i_ref, -p_.drive.current_limit_a, p_.drive.current_limit_a);
    const double i = y[I];
    const double err = i_ref - i;
    const double v_unsat = kp_v_per_a_ * err + ki_v_per_as_ * y[Z];
    const double vbus = p_.drive.bus_voltage_v;
    const double v = std::clamp(v_unsat, -vbus, vbus);
    out.saturated = std::abs(v_unsat) > vbus;
    // Conditional integration: freeze the integrator while saturated and pushing further.
    out.dy[Z] = (out.saturated && err * v_unsat > 0.0) ? 0.0 : err;
    // Armature: L di/dt = V - R i - Ke w, Ke = kt in SI. Back-EMF caps i at speed.
    out.dy[I] = (v - m.terminal_resistance_ohm * i - m.torque_constant_nm_per_a * omega) / m.terminal_inductance_h;
    out.motor_torque_nm = m.torque_constant_nm_per_a * i;
    double t_fric = 0.0;
    if (p_.layers.friction) {
      t_fric = p_.friction.motor_coulomb_nm * std::tanh(v1 / vs) + p_.friction.motor_viscous_nm_per_radps * omega;
    }
    torque = out.motor_torque_nm - t_fric;
    p_in = v * i;
    diss += m.terminal_resistance_ohm * i * i + t_fric * omega;
    out.current_a = i;
    out.current_ref_a = i_ref;
    out.voltage_v = v;
  } else if (p_.input_mode == SeaInputMode::Current) {
    // Ideal current source: torque = kt * i_cmd, no electrical dynamics.
    out.current_a = out.current_ref_a = in.current_cmd_a;
    out.motor_torque_nm = p_.motor.torque_constant_nm_per_a * in.current_cmd_a;
    torque = out.motor_torque_nm;
    p_in = torque * omega;
  } else {
    torque_path = false;  // thesis: F acts on m1 "through a rigid transmission"
    force_direct = in.force_cmd_n;
    p_in = force_direct * v1;
  }

  const double jn2 = j_total_ * n_ * n_;
  if (torque_path) {
    // Rigid screw x1 = theta/n. Screw torque T_s = torque - J*n*a1, nut force F_s = n*beta*T_s
    // with beta = eta (driving), 1/eta' (back-driven), blended by tanh(v/vs) so it is smooth:
    //   F_s = n*T_s - c*|n*T_s|*tanh(v1/vs),  c = 1-eta or 1/eta'-1  (loss power >= 0).
    // sign(T_s) = sign(m1*torque - J*n*f1) independent of beta, so this is explicit.
    const double sigma = (m1 * torque - j_total_ * n_ * f1) >= 0.0 ? 1.0 : -1.0;
    double beta = 1.0;
    if (screw) {
      const double c = sigma * v1 >= 0.0 ? 1.0 - p_.screw.efficiency : 1.0 / p_.screw.backdrive_efficiency - 1.0;
      beta = 1.0 - c * sigma * std::tanh(v1 / vs);
    }
    out.a1 = (n_ * beta * torque + f1) / (m1 + beta * jn2);
    const double t_screw = torque - j_total_ * n_ * out.a1;
    out.actuator_force_n = n_ * beta * t_screw;
    diss += n_ * t_screw * v1 * (1.0 - beta);
  } else {
    out.a1 = (force_direct + f1) / (m1 + jn2);
    out.actuator_force_n = force_direct - jn2 * out.a1;
  }
  out.a2 = f2 / m2;

  out.dy[X1] = v1;
  out.dy[V1] = out.a1;
  out.dy[X2] = v2;
  out.dy[V2] = out.a2;
  out.dy[WIN] = p_in;
  out.dy[WD] = in.disturbance_n * v2;
  out.dy[ED] = diss;
}

void SeaPlant::reset(const SeaState& s) {
  state_ = s;
  const Vec y = pack(s);
  initial_stored_j_ = stored_energy(y) - y[WIN] - y[WD] + y[ED];
  update_truth(SeaInput{});
}

void SeaPlant::step(const SeaInput& in, double dt_s) {
  if (!(dt_s > 0.0)) return;
  if (p_.integrator == SeaIntegrator::AppendixCEuler) {
    step_appendix_c(in, dt_s);
    return;
  }
  const double steps_f = std::max(1.0, std::round(dt_s * p_.internal_rate_hz));
  const long steps = static_cast<long>(steps_f);
  const double h = dt_s / steps_f;
  Vec y = pack(state_);
  Vec tmp{};
  Eval k1, k2, k3, k4;
  for (long s = 0; s < steps; ++s) {
    derivative(y, in, k1);
    for (std::size_t j = 0; j < kN; ++j) tmp[j] = y[j] + 0.5 * h * k1.dy[j];
    derivative(tmp, in, k2);
    for (std::size_t j = 0; j < kN; ++j) tmp[j] = y[j] + 0.5 * h * k2.dy[j];
    derivative(tmp, in, k3);
    for (std::size_t j = 0; j < kN; ++j) tmp[j] = y[j] + h * k3.dy[j];
    derivative(tmp, in, k4);
    for (std::size_t j = 0; j < kN; ++j) {
      y[j] += h / 6.0 * (k1.dy[j] + 2.0 * k2.dy[j] + 2.0 * k3.dy[j] + k4.dy[j]);
    }
  }
  unpack(y, state_);
  state_.time_s += dt_s;
  update_truth(in);
}

// Thesis Appendix C lines 214-219, statement for statement: the nut first, then the heel with
// the nut's new position (semi-implicit Euler), at the control step.
void SeaPlant::step_appendix_c(const SeaInput& in, double dt_s) {
  auto& s = state_;
  const double m1 = p_.transmission_mass_kg, m2 = p_.heel_mass_kg, k = p_.spring_stiffness_n_per_m;
  const double g = p_.gravity_mps2;
  const double a1 = -g - k / m1 * (s.x1_m - s.x2_m) + in.force_cmd_n / m1;
  s.v1_mps += a1 * dt_s;
  s.x1_m += s.v1_mps * dt_s;
  const double a2 = k / m2 * (s.x1_m - s.x2_m) - g + in.disturbance_n / m2;
  s.v2_mps += a2 * dt_s;
  s.x2_m += s.v2_mps * dt_s;
  s.time_s += dt_s;
  update_truth(in);
}

void SeaPlant::update_truth(const SeaInput& in) {
  const Vec y = pack(state_);
  Eval e;
  derivative(y, in, e);
  SeaTruth& t = truth_;
  const double m1 = p_.transmission_mass_kg, m2 = p_.heel_mass_kg;
  t.time_s = state_.time_s;
  t.x1_m = y[X1];
  t.v1_mps = y[V1];
  t.a1_mps2 = e.a1;
  t.x2_m = y[X2];
  t.v2_mps = y[V2];
  t.a2_mps2 = e.a2;
  t.spring_deflection_m = y[X2] - y[X1];
  t.spring_force_n = p_.spring_stiffness_n_per_m * (y[X1] - y[X2]);
  t.actuator_force_n = e.actuator_force_n;
  t.motor_angle_rad = n_ * y[X1];
  t.motor_speed_radps = n_ * y[V1];
  t.motor_overspeed = p_.layers.motor && std::abs(t.motor_speed_radps) > p_.motor.max_speed_radps;
  t.motor_torque_nm = e.motor_torque_nm;
  t.motor_current_a = e.current_a;
  t.current_ref_a = e.current_ref_a;
  t.motor_voltage_v = e.voltage_v;
  t.voltage_saturated = e.saturated;
  t.heel_stop_force_n = e.heel_stop_n;
  t.transmission_stop_force_n = e.nut_stop_n;
  t.disturbance_n = in.disturbance_n;
  t.kinetic_energy_j = 0.5 * (m1 + j_total_ * n_ * n_) * y[V1] * y[V1] + 0.5 * m2 * y[V2] * y[V2];
  const double defl = y[X1] - y[X2];
  t.spring_energy_j = 0.5 * p_.spring_stiffness_n_per_m * defl * defl;
  t.gravity_energy_j = (m1 * y[X1] + m2 * y[X2]) * p_.gravity_mps2;
  t.magnetic_energy_j = p_.layers.motor ? 0.5 * p_.motor.terminal_inductance_h * y[I] * y[I] : 0.0;
  const double stored = stored_energy(y);
  t.stop_energy_j = stored - t.kinetic_energy_j - t.spring_energy_j - t.gravity_energy_j - t.magnetic_energy_j;
  t.work_input_j = y[WIN];
  t.work_disturbance_j = y[WD];
  t.energy_dissipated_j = y[ED];
  t.energy_balance_error_j = stored - y[WIN] - y[WD] + y[ED] - initial_stored_j_;
}

}  // namespace talus::sim
