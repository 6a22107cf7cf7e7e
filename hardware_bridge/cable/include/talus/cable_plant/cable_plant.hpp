#pragma once
// Simulated cable-driven ankle-foot orthosis worn by a virtual human (IFAC 2024 eq. 1-3, Sec. 5).
//
//   ankle   J q'' = r_a T - f(q, q') - G(q) - d_ext + tau_human                  (eq. 1)
//   motor   J_m theta'' = Kt i - b_m theta' - tau_c tanh(theta'/w_s) - g(theta') r_m T_m / N  (eq. 3)
//   cable   s = r_m theta / N - r_a q;  T = max(0, k s + c s') if s > 0 else 0 (slack: no force)
//           T_m = T exp(mu beta tanh(v / v_s))  (Bowden sheath capstan friction)
//   drive   i' = (clamp(i_cmd, supply/back-EMF/peak limits) - i) / tau_i
//
// Fixed-step RK4 at internal_rate_hz with the current command held (ZOH) over the tick; the
// healthy trajectory is interpolated (cubic Hermite) between the samples at the two tick ends.
// step() does not allocate; results are deterministic for a given seed.
#include <array>
#include <cstdint>

#include "talus/cable_plant/params.hpp"
#include "talus/sim/rng.hpp"
#include "talus/sim/sensors.hpp"

namespace talus::cable_plant {

// What the virtual human would do without the orthosis at one instant (talus_gait output).
struct HealthyAnkleSample {
  double angle_rad = 0.0;       // q_h, dorsiflexion positive
  double velocity_radps = 0.0;  // q_h'
  double accel_radps2 = 0.0;    // q_h''
  double heel_load = 0.0;       // normalised plantar load under the heel, 0..1
  double toe_load = 0.0;        // normalised plantar load under the toes, 0..1
  double phase = 0.0;           // gait phase [0, 1) (recorded in the truth only)
  double stride_period_s = 1.0;
};

struct CableCommand {
  double motor_current_a = 0.0;  // held over the tick (ZOH)
};

// Ground truth at the end of the last tick.
struct CableTruth {
  double time_s = 0.0;
  double ankle_angle_rad = 0.0;
  double ankle_velocity_radps = 0.0;
  double ankle_accel_radps2 = 0.0;
  double motor_angle_rad = 0.0;  // motor shaft
  double motor_velocity_radps = 0.0;
  double motor_accel_radps2 = 0.0;
  double motor_current_a = 0.0;  // actual winding current
  double cable_stretch_m = 0.0;  // s (negative = slack length)
  double cable_tension_n = 0.0;  // ankle side (what the load cell sees)
  double cable_tension_motor_side_n = 0.0;
  bool cable_slack = true;         // s <= 0: no force transmitted
  double cable_torque_nm = 0.0;    // r_a T on the ankle
  double human_torque_nm = 0.0;    // virtual human's ankle torque (dorsiflexion positive)
  double disturbance_nm = 0.0;     // d_ext of eq. 1 (left-hand-side sign)
  double healthy_angle_rad = 0.0;  // q_h the human is tracking
  double heel_load = 0.0;
  double toe_load = 0.0;
  double gait_phase = 0.0;
  double stride_period_s = 0.0;
  // Energy bookkeeping since reset(): stored(t) - stored(0) = work_in - dissipated (to RK4 error).
  double stored_energy_j = 0.0;
  double stored_energy_start_j = 0.0;  // at reset()/set_state()
  double work_in_j = 0.0;              // motor electromagnetic torque + human + disturbance
  double dissipated_j = 0.0;           // all friction, damping, gear and sheath losses
};

// What the data-acquisition hardware reports at the end of the tick.
struct CableMeasurement {
  std::int64_t hw_time_ns = 0;
  double ankle_angle_rad = 0.0;
  double ankle_velocity_radps = 0.0;
  double motor_angle_rad = 0.0;
  double motor_velocity_radps = 0.0;
  double cable_tension_n = 0.0;
  double heel_fsr_v = 0.0;
  double toe_fsr_v = 0.0;
  double motor_current_a = 0.0;
  std::int32_t ankle_encoder_counts = 0;
  std::int32_t motor_encoder_counts = 0;
  std::int32_t load_cell_adc = 0;  // signed code (0 = 0 V)
  std::uint16_t heel_fsr_adc = 0;  // offset-binary code of the +-10 V input
  std::uint16_t toe_fsr_adc = 0;
  std::int16_t motor_current_adc = 0;  // signed code
};

// Full mechanical state (for scenarios and tests).
struct CablePlantState {
  double ankle_angle_rad = 0.0;
  double ankle_velocity_radps = 0.0;
  double motor_angle_rad = 0.0;
  double motor_velocity_radps = 0.0;
  double motor_current_a = 0.0;
};

class CablePlant {
 public:
  // Validates the parameters (std::invalid_argument with the offending field).
  explicit CablePlant(const CablePlantParams& params);

  // Starts at t = 0 on the healthy trajectory, at rest relative to it, motor wound to
  // params.initial_tension_n. Re-seeds all noise streams.
  void reset(const HealthyAnkleSample& healthy_now, std::uint64_t seed);
  // Overwrites the mechanical state (keeps time, bookkeeping restarts from here).
  void set_state(const CablePlantState& s);

  // Advances one tick with the command held; healthy_next is the healthy sample at the END of
  // the tick. Returns the measurement taken at the end of the tick. Allocation-free.
  const CableMeasurement& step(const CableCommand& cmd, const HealthyAnkleSample& healthy_next);

  const CableTruth& truth() const { return truth_; }
  const CableMeasurement& measurement() const { return meas_; }
  const CablePlantParams& params() const { return p_; }
  CablePlantState state() const;
  int substeps_per_tick() const { return substeps_; }
  double internal_dt_s() const { return dt_int_; }

  // Cable model (pure, public for tests): ankle-side tension for stretch s and stretch rate sd.
  static double cable_tension_n(const CableParams& c, double stretch_m, double stretch_rate_mps);
  // Stored mechanical energy of a state (kinetic + passive + gravity + cable spring).
  double stored_energy_j(const CablePlantState& s) const;
  // Motor angle at which the cable is just taut for ankle angle q (s = 0).
  double taut_motor_angle_rad(double q_rad) const;

 private:
  enum : int { kQ = 0, kQd, kTh, kThd, kI, kWin, kWdiss, kN };
  using Vec = std::array<double, kN>;

  struct Inputs {  // held or interpolated inside one tick
    double i_cmd_a;
    double d_ext_nm;
    HealthyAnkleSample h0, h1;
    double t0_s;
  };
  struct Forces {
    double tension_n, tension_motor_n, human_nm, qdd, thdd, i_a;
  };

  HealthyAnkleSample healthy_at(const Inputs& in, double t_s) const;
  Vec derivative(const Vec& x, const Inputs& in, double t_s, Forces* out) const;
  double human_torque_nm(double q, double qd, const HealthyAnkleSample& h) const;
  void sense();
  // The forces at the current state under `motor_current_a` into the truth, then the sensors.
  void settle(double motor_current_a);
  double next_disturbance_nm();

  CablePlantParams p_;
  int substeps_ = 10;
  double dt_int_ = 1e-4;
  double motor_inertia_kgm2_ = 0.0;
  double sheath_exponent_ = 0.0;

  Vec x_{};
  double time_s_ = 0.0;
  std::int64_t tick_ = 0;
  HealthyAnkleSample healthy_{};
  double stored0_j_ = 0.0;

  // sensors (owned, allocation-free after construction)
  sim::QuadratureEncoder ankle_enc_;
  sim::QuadratureEncoder motor_enc_;
  sim::VelocityEstimator ankle_vel_;
  sim::VelocityEstimator motor_vel_;
  sim::Adc load_cell_adc_;
  sim::Adc heel_adc_;
  sim::Adc toe_adc_;
  sim::Adc current_adc_;
  sim::Fsr402 fsr_;
  sim::GaussianRng dist_rng_;
  double dist_noise_state_ = 0.0;
  double dist_now_nm_ = 0.0;

  CableTruth truth_{};
  CableMeasurement meas_{};
};

}  // namespace talus::cable_plant
