#include "talus/cable_plant/cable_plant.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "talus/cable_plant/ankle_model.hpp"

namespace talus::cable_plant {
namespace {

constexpr double kTwoPi = 6.283185307179586;

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("CablePlantParams: ") + what);
}

void validate(const CablePlantParams& p) {
  require(p.tick_s > 0.0, "tick_s must be > 0");
  require(p.internal_rate_hz >= 10000.0, "internal_rate_hz must be >= 10000");
  require(p.ankle.inertia_kgm2 > 0.0, "ankle.inertia_kgm2 must be > 0");
  require(p.ankle.passive_k1_nm_per_rad >= 0.0, "ankle.passive_k1_nm_per_rad must be >= 0");
  require(p.ankle.damping_b1_nm >= 0.0 && p.ankle.damping_b2_s_per_rad >= 0.0 && p.ankle.damping_b3_nms_per_rad >= 0.0,
          "ankle damping B1, B2, B3 must be >= 0");
  require(p.ankle.mass_kg >= 0.0 && p.ankle.com_distance_m >= 0.0, "ankle mass/COM must be >= 0");
  require(p.human.stiffness_stance_nm_per_rad >= 0.0 && p.human.stiffness_swing_nm_per_rad >= 0.0 &&
              p.human.damping_stance_nms_per_rad >= 0.0 && p.human.damping_swing_nms_per_rad >= 0.0,
          "human impedance must be >= 0");
  require(p.human.torque_limit_nm >= 0.0, "human.torque_limit_nm must be >= 0");
  require(p.cable.stiffness_n_per_m > 0.0, "cable.stiffness_n_per_m must be > 0");
  require(p.cable.damping_ns_per_m >= 0.0, "cable.damping_ns_per_m must be >= 0");
  require(p.cable.ankle_lever_m > 0.0 && p.cable.spool_radius_m > 0.0, "cable radii must be > 0");
  require(p.cable.sheath_friction_coeff >= 0.0 && p.cable.sheath_wrap_angle_rad >= 0.0,
          "sheath friction/wrap must be >= 0");
  require(p.cable.sheath_slip_velocity_mps > 0.0, "cable.sheath_slip_velocity_mps must be > 0");
  require(p.motor.torque_constant_nm_per_a > 0.0, "motor.torque_constant_nm_per_a must be > 0");
  require(p.motor.terminal_resistance_ohm > 0.0, "motor.terminal_resistance_ohm must be > 0");
  require(p.motor.rotor_inertia_kgm2 + p.motor.gear_inertia_kgm2 > 0.0, "motor inertia must be > 0");
  require(p.motor.gear_ratio > 0.0, "motor.gear_ratio must be > 0");
  require(p.motor.gear_efficiency > 0.0 && p.motor.gear_efficiency <= 1.0, "motor.gear_efficiency must be in (0, 1]");
  require(p.motor.viscous_damping_nms_per_rad >= 0.0 && p.motor.coulomb_friction_nm >= 0.0,
          "motor friction must be >= 0");
  require(p.motor.friction_velocity_radps > 0.0, "motor.friction_velocity_radps must be > 0");
  require(p.drive.supply_v > 0.0 && p.drive.peak_current_a > 0.0, "drive supply/peak must be > 0");
  require(p.sensors.load_cell_gain_v_per_n > 0.0, "sensors.load_cell_gain_v_per_n must be > 0");
  require(p.sensors.current_monitor_v_per_a > 0.0, "sensors.current_monitor_v_per_a must be > 0");
  require(p.disturbance.noise_rms_nm >= 0.0 && p.disturbance.noise_bandwidth_hz > 0.0,
          "disturbance noise must be >= 0 with bandwidth > 0");
  require(p.initial_tension_n >= 0.0, "initial_tension_n must be >= 0");
}

int bipolar_code(const sim::Adc& adc, std::uint32_t code) {
  return static_cast<int>(code) - static_cast<int>((adc.max_code() + 1u) / 2u);
}

}  // namespace

CablePlant::CablePlant(const CablePlantParams& params)
    : p_(params),
      ankle_enc_(params.sensors.ankle_encoder),
      motor_enc_(params.sensors.motor_encoder),
      ankle_vel_(params.sensors.ankle_velocity),
      motor_vel_(params.sensors.motor_velocity),
      load_cell_adc_(params.sensors.load_cell_adc, 1),
      heel_adc_(params.sensors.fsr_adc, 2),
      toe_adc_(params.sensors.fsr_adc, 3),
      current_adc_(params.sensors.current_adc, 4),
      fsr_(params.sensors.fsr),
      dist_rng_(5) {
  validate(p_);
  substeps_ = std::max(1, static_cast<int>(std::ceil(p_.internal_rate_hz * p_.tick_s - 1e-9)));
  dt_int_ = p_.tick_s / substeps_;
  motor_inertia_kgm2_ = p_.motor.rotor_inertia_kgm2 + p_.motor.gear_inertia_kgm2;
  sheath_exponent_ = p_.cable.sheath_friction_coeff * p_.cable.sheath_wrap_angle_rad;
  const double tau_i = p_.drive.current_time_constant_s;
  require(tau_i <= 0.0 || tau_i >= 0.5 * dt_int_,
          "drive.current_time_constant_s must be <= 0 (ideal) or >= half the internal step");
  // RK4 is stable for |lambda dt| < 2.8; keep the stiffest cable mode far inside.
  const double m_ankle = p_.ankle.inertia_kgm2 / (p_.cable.ankle_lever_m * p_.cable.ankle_lever_m);
  const double ratio = p_.motor.gear_ratio / p_.cable.spool_radius_m;
  const double m_motor = motor_inertia_kgm2_ * ratio * ratio;
  const double w_cable = std::sqrt(p_.cable.stiffness_n_per_m * (1.0 / m_ankle + 1.0 / m_motor));
  require(w_cable * dt_int_ < 1.0, "cable mode too stiff for internal_rate_hz (raise the rate)");
  reset(HealthyAnkleSample{}, 1);
}

double CablePlant::cable_tension_n(const CableParams& c, double s, double sd) {
  if (s <= 0.0) return 0.0;  // slack: a cable cannot push
  // Damping only while taut; clamp so a fast-unloading damper never makes the cable push.
  return std::max(0.0, c.stiffness_n_per_m * s + c.damping_ns_per_m * sd);
}

double CablePlant::taut_motor_angle_rad(double q) const {
  return p_.motor.gear_ratio * p_.cable.ankle_lever_m * q / p_.cable.spool_radius_m;
}

double CablePlant::stored_energy_j(const CablePlantState& s) const {
  const auto& a = p_.ankle;
  const double stretch =
      p_.cable.spool_radius_m * s.motor_angle_rad / p_.motor.gear_ratio - p_.cable.ankle_lever_m * s.ankle_angle_rad;
  double e = 0.5 * a.inertia_kgm2 * s.ankle_velocity_radps * s.ankle_velocity_radps +
             0.5 * motor_inertia_kgm2_ * s.motor_velocity_radps * s.motor_velocity_radps +
             passive_potential_j(a, s.ankle_angle_rad) + gravity_potential_j(a, s.ankle_angle_rad);
  if (stretch > 0.0) e += 0.5 * p_.cable.stiffness_n_per_m * stretch * stretch;
  return e;
}

CablePlantState CablePlant::state() const { return CablePlantState{x_[kQ], x_[kQd], x_[kTh], x_[kThd], x_[kI]}; }

void CablePlant::set_state(const CablePlantState& s) {
  x_[kQ] = s.ankle_angle_rad;
  x_[kQd] = s.ankle_velocity_radps;
  x_[kTh] = s.motor_angle_rad;
  x_[kThd] = s.motor_velocity_radps;
  x_[kI] = s.motor_current_a;
  x_[kWin] = 0.0;
  x_[kWdiss] = 0.0;
  stored0_j_ = stored_energy_j(s);
  ankle_vel_.reset();
  motor_vel_.reset();
  settle(0.0);
}

void CablePlant::settle(double motor_current_a) {
  const Inputs in{motor_current_a, dist_now_nm_, healthy_, healthy_, time_s_};
  Forces f{};
  derivative(x_, in, time_s_, &f);
  truth_.ankle_accel_radps2 = f.qdd;
  truth_.motor_accel_radps2 = f.thdd;
  if (p_.drive.current_time_constant_s <= 0.0) x_[kI] = f.i_a;
  truth_.cable_tension_n = f.tension_n;
  truth_.cable_tension_motor_side_n = f.tension_motor_n;
  truth_.human_torque_nm = f.human_nm;
  sense();
}

void CablePlant::reset(const HealthyAnkleSample& h, std::uint64_t seed) {
  time_s_ = 0.0;
  tick_ = 0;
  healthy_ = h;
  const bool noise = p_.sensor_noise;
  load_cell_adc_.reseed(sim::derive_seed(seed, 1));
  heel_adc_.reseed(sim::derive_seed(seed, 2));
  toe_adc_.reseed(sim::derive_seed(seed, 3));
  current_adc_.reseed(sim::derive_seed(seed, 4));
  for (sim::Adc* adc : {&load_cell_adc_, &heel_adc_, &toe_adc_, &current_adc_}) adc->set_noise_enabled(noise);
  dist_rng_.reseed(sim::derive_seed(seed, 5));
  dist_noise_state_ = 0.0;
  dist_now_nm_ = p_.disturbance.bias_nm;

  CablePlantState s;
  s.ankle_angle_rad = h.angle_rad;
  s.ankle_velocity_radps = h.velocity_radps;
  const double s0 = p_.initial_tension_n / p_.cable.stiffness_n_per_m;
  s.motor_angle_rad = taut_motor_angle_rad(h.angle_rad) + p_.motor.gear_ratio * s0 / p_.cable.spool_radius_m;
  s.motor_velocity_radps = taut_motor_angle_rad(h.velocity_radps);  // moving with the ankle
  s.motor_current_a = 0.0;
  set_state(s);
}

HealthyAnkleSample CablePlant::healthy_at(const Inputs& in, double t) const {
  const double dt = p_.tick_s;
  const double u = std::clamp((t - in.t0_s) / dt, 0.0, 1.0);
  // Cubic Hermite on angle/velocity, linear on acceleration and loads.
  const double u2 = u * u, u3 = u2 * u;
  const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
  const double d00 = 6 * u2 - 6 * u, d10 = 3 * u2 - 4 * u + 1, d01 = -6 * u2 + 6 * u, d11 = 3 * u2 - 2 * u;
  const auto& a = in.h0;
  const auto& b = in.h1;
  HealthyAnkleSample h = b;
  h.angle_rad = h00 * a.angle_rad + h10 * dt * a.velocity_radps + h01 * b.angle_rad + h11 * dt * b.velocity_radps;
  h.velocity_radps =
      (d00 * a.angle_rad + d10 * dt * a.velocity_radps + d01 * b.angle_rad + d11 * dt * b.velocity_radps) / dt;
  h.accel_radps2 = (1 - u) * a.accel_radps2 + u * b.accel_radps2;
  h.heel_load = (1 - u) * a.heel_load + u * b.heel_load;
  h.toe_load = (1 - u) * a.toe_load + u * b.toe_load;
  return h;
}

double CablePlant::human_torque_nm(double q, double qd, const HealthyAnkleSample& h) const {
  const auto& hp = p_.human;
  if (!hp.enabled) return 0.0;
  const double w = std::clamp(h.heel_load + h.toe_load, 0.0, 1.0);  // 0 swing .. 1 stance
  const double k = hp.stiffness_swing_nm_per_rad + w * (hp.stiffness_stance_nm_per_rad - hp.stiffness_swing_nm_per_rad);
  const double b = hp.damping_swing_nms_per_rad + w * (hp.damping_stance_nms_per_rad - hp.damping_swing_nms_per_rad);
  double tau = k * (h.angle_rad - q) + b * (h.velocity_radps - qd);
  if (hp.feedforward) {
    tau += p_.ankle.inertia_kgm2 * h.accel_radps2 + passive_moment_nm(p_.ankle, h.angle_rad, h.velocity_radps) +
           gravity_moment_nm(p_.ankle, h.angle_rad);
  }
  return std::clamp(tau, -hp.torque_limit_nm, hp.torque_limit_nm);
}

CablePlant::Vec CablePlant::derivative(const Vec& x, const Inputs& in, double t, Forces* out) const {
  const auto& a = p_.ankle;
  const auto& c = p_.cable;
  const auto& m = p_.motor;
  const double q = x[kQ], qd = x[kQd], th = x[kTh], thd = x[kThd], i = x[kI];

  // Cable (Bowden): stretch, ankle-side tension, capstan friction in the sheath.
  const double n_over_r = m.gear_ratio / c.spool_radius_m;
  const double s = th / n_over_r - c.ankle_lever_m * q;
  const double sd = thd / n_over_r - c.ankle_lever_m * qd;
  const double tension = cable_tension_n(c, s, sd);
  const double v_motor = thd / n_over_r;  // cable speed into the spool
  const double tension_motor = tension * std::exp(sheath_exponent_ * std::tanh(v_motor / c.sheath_slip_velocity_mps));

  // Ankle, eq. 1: J q'' = tau_cable + tau_human - f - G - d.
  const HealthyAnkleSample h = healthy_at(in, t);
  const double tau_h = human_torque_nm(q, qd, h);
  const double f_d = passive_damping_nm(a, qd);
  const double qdd =
      (c.ankle_lever_m * tension + tau_h - passive_elastic_nm(a, q) - f_d - gravity_moment_nm(a, q) - in.d_ext_nm) /
      a.inertia_kgm2;

  // Motor, eq. 3, with the cable load through the gearhead (efficiency against the power flow).
  const double sig = std::tanh(thd / m.friction_velocity_radps);
  const double g =
      1.0 + (1.0 / m.gear_efficiency - 1.0) * std::max(sig, 0.0) - (1.0 - m.gear_efficiency) * std::max(-sig, 0.0);
  const double load_ideal = tension_motor / n_over_r;
  const double tau_fric = m.viscous_damping_nms_per_rad * thd + m.coulomb_friction_nm * sig;

  // Drive: current limits (peak, supply minus back-EMF), first-order current loop.
  const double ke = m.torque_constant_nm_per_a;  // SI: V s/rad == N m/A
  const double r = m.terminal_resistance_ohm;
  const double i_hi = std::min(p_.drive.peak_current_a, (p_.drive.supply_v - ke * thd) / r);
  const double i_lo = std::max(-p_.drive.peak_current_a, (-p_.drive.supply_v - ke * thd) / r);
  const double i_ref = std::min(std::max(in.i_cmd_a, i_lo), i_hi);
  const double tau_i = p_.drive.current_time_constant_s;
  const double i_used = tau_i > 0.0 ? i : i_ref;  // ideal drive: the current is the (limited) command
  const double thdd_used = (m.torque_constant_nm_per_a * i_used - tau_fric - g * load_ideal) / motor_inertia_kgm2_;

  Vec dx{};
  dx[kQ] = qd;
  dx[kQd] = qdd;
  dx[kTh] = thd;
  dx[kThd] = thdd_used;
  dx[kI] = tau_i > 0.0 ? (i_ref - i) / tau_i : 0.0;
  dx[kWin] = m.torque_constant_nm_per_a * i_used * thd + tau_h * qd - in.d_ext_nm * qd;
  const double p_cable = s > 0.0 ? (tension - c.stiffness_n_per_m * s) * sd : 0.0;
  dx[kWdiss] = tau_fric * thd + (g - 1.0) * load_ideal * thd + (tension_motor - tension) * v_motor + p_cable + f_d * qd;
  if (out) *out = Forces{tension, tension_motor, tau_h, qdd, thdd_used, i_used};
  return dx;
}

double CablePlant::next_disturbance_nm() {
  const auto& d = p_.disturbance;
  double v = d.bias_nm + d.sine_amplitude_nm * std::sin(kTwoPi * d.sine_frequency_hz * time_s_);
  if (d.noise_rms_nm > 0.0) {
    const double rho = std::exp(-kTwoPi * d.noise_bandwidth_hz * p_.tick_s);  // Ornstein-Uhlenbeck
    dist_noise_state_ = rho * dist_noise_state_ + std::sqrt(1.0 - rho * rho) * d.noise_rms_nm * dist_rng_.normal();
    v += dist_noise_state_;
  }
  return v;
}

const CableMeasurement& CablePlant::step(const CableCommand& cmd, const HealthyAnkleSample& healthy_next) {
  dist_now_nm_ = next_disturbance_nm();
  Inputs in{cmd.motor_current_a, dist_now_nm_, healthy_, healthy_next, time_s_};
  const double h = dt_int_;
  double t = time_s_;
  for (int k = 0; k < substeps_; ++k) {
    const Vec k1 = derivative(x_, in, t, nullptr);
    Vec xt;
    for (int j = 0; j < kN; ++j) xt[j] = x_[j] + 0.5 * h * k1[j];
    const Vec k2 = derivative(xt, in, t + 0.5 * h, nullptr);
    for (int j = 0; j < kN; ++j) xt[j] = x_[j] + 0.5 * h * k2[j];
    const Vec k3 = derivative(xt, in, t + 0.5 * h, nullptr);
    for (int j = 0; j < kN; ++j) xt[j] = x_[j] + h * k3[j];
    const Vec k4 = derivative(xt, in, t + h, nullptr);
    for (int j = 0; j < kN; ++j) x_[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
    t = time_s_ + (k + 1) * h;
  }
  ++tick_;
  time_s_ = static_cast<double>(tick_) * p_.tick_s;  // no drift from summing dt
  healthy_ = healthy_next;

  settle(cmd.motor_current_a);
  return meas_;
}

void CablePlant::sense() {
  const auto& c = p_.cable;
  const auto& sp = p_.sensors;
  const double q = x_[kQ], th = x_[kTh];
  const double stretch = c.spool_radius_m * th / p_.motor.gear_ratio - c.ankle_lever_m * q;

  truth_.time_s = time_s_;
  truth_.ankle_angle_rad = q;
  truth_.ankle_velocity_radps = x_[kQd];
  truth_.motor_angle_rad = th;
  truth_.motor_velocity_radps = x_[kThd];
  truth_.motor_current_a = x_[kI];
  truth_.cable_stretch_m = stretch;
  truth_.cable_slack = stretch <= 0.0;
  truth_.cable_torque_nm = c.ankle_lever_m * truth_.cable_tension_n;
  truth_.disturbance_nm = dist_now_nm_;
  truth_.healthy_angle_rad = healthy_.angle_rad;
  truth_.heel_load = healthy_.heel_load;
  truth_.toe_load = healthy_.toe_load;
  truth_.gait_phase = healthy_.phase;
  truth_.stride_period_s = healthy_.stride_period_s;
  truth_.work_in_j = x_[kWin];
  truth_.dissipated_j = x_[kWdiss];
  truth_.stored_energy_j = stored_energy_j(state());
  truth_.stored_energy_start_j = stored0_j_;

  meas_.hw_time_ns = tick_ * static_cast<std::int64_t>(std::llround(p_.tick_s * 1e9));
  const auto ankle_counts = ankle_enc_.count(q);
  const auto motor_counts = motor_enc_.count(th);
  meas_.ankle_encoder_counts = static_cast<std::int32_t>(ankle_counts);
  meas_.motor_encoder_counts = static_cast<std::int32_t>(motor_counts);
  meas_.ankle_angle_rad = ankle_enc_.angle_from_count(ankle_counts);
  meas_.motor_angle_rad = motor_enc_.angle_from_count(motor_counts);
  meas_.ankle_velocity_radps = ankle_vel_.update(meas_.ankle_angle_rad, p_.tick_s);
  meas_.motor_velocity_radps = motor_vel_.update(meas_.motor_angle_rad, p_.tick_s);

  const auto lc = load_cell_adc_.sample(sp.load_cell_gain_v_per_n * truth_.cable_tension_n + sp.load_cell_offset_v);
  meas_.load_cell_adc = bipolar_code(load_cell_adc_, lc);
  meas_.cable_tension_n = (load_cell_adc_.code_to_volts(lc) - sp.load_cell_offset_v) / sp.load_cell_gain_v_per_n;

  const auto heel = heel_adc_.sample(fsr_.divider_voltage(healthy_.heel_load * sp.heel_full_load_force_n));
  const auto toe = toe_adc_.sample(fsr_.divider_voltage(healthy_.toe_load * sp.toe_full_load_force_n));
  meas_.heel_fsr_adc = static_cast<std::uint16_t>(std::min<std::uint32_t>(heel, 0xFFFFu));
  meas_.toe_fsr_adc = static_cast<std::uint16_t>(std::min<std::uint32_t>(toe, 0xFFFFu));
  meas_.heel_fsr_v = heel_adc_.code_to_volts(heel);
  meas_.toe_fsr_v = toe_adc_.code_to_volts(toe);

  const auto ic = current_adc_.sample(sp.current_monitor_v_per_a * x_[kI]);
  meas_.motor_current_adc = static_cast<std::int16_t>(std::clamp(bipolar_code(current_adc_, ic), -32768, 32767));
  meas_.motor_current_a = current_adc_.code_to_volts(ic) / sp.current_monitor_v_per_a;
}

}  // namespace talus::cable_plant
