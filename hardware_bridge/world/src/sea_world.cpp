#include "talus/world/sea_world.hpp"

#include <cmath>

#include "talus/gait/ankle_reference.hpp"

namespace talus::world {
namespace {

sim::SeaState initial_state(const SeaWorldParams& p) {
  if (!p.start_at_rest) return {};
  const auto& pl = p.sim.plant;
  const double x2 = std::isnan(p.rest_heel_m) ? gait::heel_reference(0.0, p.strides.period(0)).z_m : p.rest_heel_m;
  sim::SeaState s;
  s.x2_m = x2;
  s.x1_m = x2 + pl.heel_mass_kg * pl.gravity_mps2 / pl.spring_stiffness_n_per_m;  // spring holds the heel
  return s;
}

}  // namespace

SeaWorld::SeaWorld(const SeaWorldParams& p)
    : p_(p),
      clock_(p.strides),
      plant_(p.sim.plant, initial_state(p)),
      sensors_(p.sim.sensors, p.sim.plant.screw.lead_m),
      internal_dt_s_(1.0 / p.sim.plant.internal_rate_hz) {}

double SeaWorld::heel_load_n(double phase) const {
  double d = p_.disturbance_on ? gait::ground_disturbance_n(phase, p_.disturbance) : 0.0;
  if (p_.wearer_stiffness_npm > 0.0 || p_.wearer_damping_nspm > 0.0) {
    const auto user = gait::heel_reference(phase, clock_.period_s());
    const auto& t = plant_.truth();
    d += p_.wearer_stiffness_npm * (user.z_m - t.x2_m) + p_.wearer_damping_nspm * (user.dz_mps - t.v2_mps);
  }
  return d;
}

void SeaWorld::step(double u, double dt_s) {
  sim::SeaInput in;
  if (force_input()) in.force_cmd_n = u;
  else in.current_cmd_a = u;
  const int n = std::max(1, static_cast<int>(std::lround(dt_s / internal_dt_s_)));
  const double h = dt_s / n;
  const bool held = p_.disturbance_sampling == SeaWorldParams::DisturbanceSampling::PerStep;
  const double d_step = heel_load_n(clock_.phase());
  for (int i = 0; i < n; ++i) {
    in.disturbance_n = held ? d_step : heel_load_n(clock_.phase());  // d at the start of the substep
    last_disturbance_n_ = in.disturbance_n;
    plant_.step(in, h);
    clock_.advance(h);
  }
}

double SeaWorld::arch_load_n() const { return gait::foot_loads(clock_.phase(), p_.foot_loads).arch * p_.arch_fsr_peak_n; }

const sim::SeaSensorFrame& SeaWorld::sample(double dt_s) { return sensors_.sample(plant_.truth(), arch_load_n(), dt_s); }

}  // namespace talus::world
