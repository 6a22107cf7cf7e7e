#pragma once
// The simulated series-elastic orthosis on a walking subject: gait clock -> ground-reaction
// disturbance d(t) and foot loads -> SeaPlant (thesis eq. 4.1-4.2 + fidelity layers) ->
// sensor chain. The one composition both the bridge's sim-sea backend and offline runs use,
// so a distributed run and an offline run of the same case integrate the same equations.
#include <cstdint>
#include <limits>

#include "talus/gait/ankle_reference.hpp"
#include "talus/gait/disturbance.hpp"
#include "talus/gait/foot_load.hpp"
#include "talus/gait/gait_clock.hpp"
#include "talus/sim/sea_params.hpp"
#include "talus/sim/sea_plant.hpp"
#include "talus/sim/sea_sensors.hpp"

namespace talus::world {

struct SeaWorldParams {
  sim::SeaSimParams sim = sim::sea_realistic_preset();
  gait::StrideSchedule strides = gait::StrideSchedule::constant(1.0);
  gait::GroundDisturbanceParams disturbance{};
  bool disturbance_on = true;
  gait::FootLoadParams foot_loads{};
  double arch_fsr_peak_n = 40.0;  // force on the arch FSR at full arch load (FSR 402 range 0.2-100 N; estimate)
  // Initial state: false = every state 0 (thesis Appendix C); true = heel hanging at rest on
  // the spring with the heel at rest_heel_m (NaN: the healthy reference of phase 0).
  bool start_at_rest = true;
  double rest_heel_m = std::numeric_limits<double>::quiet_NaN();
  // The wearer is the plant's layer (f) (sim.plant.layers.wearer, sim.wearer): the subject's
  // ankle impedance of gait::ankle_impedance towards their healthy trajectory, scaled by
  // disturbance.weight_kg, and d(t) only while the heel is loaded. On top of it (or alone), an
  // extra constant heel impedance towards the same trajectory, K (z_user - z_h) +
  // B (dz_user - dz_h) (0 = none; talus-sim --wearer-stiffness, for experiments).
  double wearer_stiffness_npm = 0.0;
  double wearer_damping_nspm = 0.0;
  // How d(t) is sampled inside one step(): at every internal RK4 substep (physical), or once at
  // the start of the step and held (as thesis Appendix C and talus-sim do per control tick).
  enum class DisturbanceSampling { PerSubstep, PerStep } disturbance_sampling = DisturbanceSampling::PerSubstep;
};

class SeaWorld {
 public:
  explicit SeaWorld(const SeaWorldParams& p);

  // Advances by dt_s with the actuator input held (zero-order hold). The disturbance follows
  // the gait inside the step: the plant is stepped at its internal rate with d(t) updated
  // every internal step. Allocation-free.
  void step(double force_or_current, double dt_s);

  // Samples the sensors; dt_s is the time since the previous sample (velocity estimators).
  const sim::SeaSensorFrame& sample(double dt_s);

  const sim::SeaTruth& truth() const { return plant_.truth(); }
  const gait::GaitPhase& gait() const { return clock_.state(); }
  double disturbance_n() const { return last_disturbance_n_; }
  // The force on the heel the next step() starts with: d(t) of eq. 4.2 plus the wearer.
  double heel_load_now_n() const { return ground_load_n(clock_.phase()) + wearer_force_n(clock_.phase()); }
  // The wearer's ankle force on the heel now (0 without the wearer layer).
  double wearer_force_now_n() const { return wearer_force_n(clock_.phase()); }
  // Where the wearer's own gait puts the heel now: the healthy trajectory at the true phase (what the
  // wearer's impedance pulls towards, layer on or off).
  double wearer_gait_z_m() const;
  bool wearer_on() const { return p_.sim.plant.layers.wearer; }
  double arch_load_n() const;
  // The stride-phase-dependent terms the plant's heel sees, without its state, for models built
  // on this world (talus-sim's tracking floor): the ground load d(phase) as the heel carries it,
  // the wearer's impedance, and their own heel trajectory (at the current stride's period).
  struct Impedance {
    double stiffness_npm = 0.0, damping_nspm = 0.0;
  };
  double ground_load_n(double phase) const;             // d(t) (gated by the heel load with the wearer)
  Impedance wearer_impedance(double phase) const;       // K, B of the wearer's force on the heel (0 without)
  gait::HeelReference wearer_gait(double phase) const;  // the wearer's own heel trajectory at a true phase
  const sim::SeaPlant& plant() const { return plant_; }
  const SeaWorldParams& params() const { return p_; }
  bool force_input() const { return p_.sim.plant.input_mode == sim::SeaInputMode::Force; }

 private:
  double wearer_force_n(double phase) const;  // the wearer's impedance (state-dependent)

  SeaWorldParams p_;
  gait::GaitClock clock_;
  sim::SeaPlant plant_;
  sim::SeaSensors sensors_;
  double internal_dt_s_;
  double last_disturbance_n_ = 0.0;
};

}  // namespace talus::world
