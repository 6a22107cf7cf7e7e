#include "talus/world/sea_world.hpp"

#include <cmath>

#include "talus/gait/ankle_impedance.hpp"
#include "talus/gait/ankle_reference.hpp"
#include "talus/gait/foot_load.hpp"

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

double SeaWorld::ground_load_n(double phase) const {
  if (!p_.disturbance_on) return 0.0;
  if (p_.sim.plant.layers.wearer && p_.sim.wearer.heel_contact_only) {
    // Thesis §8: the heel is on the ground for a little portion of the stride; the wearer's
    // muscles carry the rest of the ankle moment and their own foot in swing.
    const double heel = gait::foot_loads(phase, p_.foot_loads).heel;
    return heel > 0.0 ? heel * gait::ground_disturbance_n(phase, p_.disturbance) : 0.0;
  }
  return gait::ground_disturbance_n(phase, p_.disturbance);
}

SeaWorld::Impedance SeaWorld::wearer_impedance(double phase) const {
  Impedance z{p_.wearer_stiffness_npm, p_.wearer_damping_nspm};
  if (p_.sim.plant.layers.wearer) {
    // Joint impedance k_theta, b_theta [per kg] -> heel: z = -L sin(theta), dz = -L dtheta, so a
    // torque k_theta (theta_u - theta) is the heel force (k_theta / L^2)(z_u - z_h).
    const auto a = gait::ankle_impedance(phase, p_.sim.wearer.ankle);
    const double per_kg_to_heel = p_.disturbance.weight_kg / (p_.sim.wearer.lever_m * p_.sim.wearer.lever_m);
    z.stiffness_npm += a.stiffness_nm_per_rad_per_kg * per_kg_to_heel;
    z.damping_nspm += a.damping_nms_per_rad_per_kg * per_kg_to_heel;
  }
  return z;
}

double SeaWorld::wearer_force_n(double phase) const {
  const Impedance z = wearer_impedance(phase);
  if (z.stiffness_npm == 0.0 && z.damping_nspm == 0.0) return 0.0;
  const auto user = wearer_gait(phase);
  const auto& t = plant_.truth();
  return z.stiffness_npm * (user.z_m - t.x2_m) + z.damping_nspm * (user.dz_mps - t.v2_mps);
}

void SeaWorld::step(double u, double dt_s) {
  sim::SeaInput in;
  if (force_input()) in.force_cmd_n = u;
  else in.current_cmd_a = u;
  const int n = std::max(1, static_cast<int>(std::lround(dt_s / internal_dt_s_)));
  const double h = dt_s / n;
  const bool held = p_.disturbance_sampling == SeaWorldParams::DisturbanceSampling::PerStep;
  const double d_step = ground_load_n(clock_.phase());
  for (int i = 0; i < n; ++i) {
    // d at the start of the substep (or held over the step); the wearer is a stiff impedance on
    // the heel and is evaluated at every substep whatever the sampling of d.
    const double phase = clock_.phase();
    in.disturbance_n = (held ? d_step : ground_load_n(phase)) + wearer_force_n(phase);
    last_disturbance_n_ = in.disturbance_n;
    plant_.step(in, h);
    clock_.advance(h);
  }
}

gait::HeelReference SeaWorld::wearer_gait(double phase) const { return gait::heel_reference(phase, clock_.period_s()); }

double SeaWorld::wearer_gait_z_m() const { return wearer_gait(clock_.phase()).z_m; }

double SeaWorld::arch_load_n() const {
  return gait::foot_loads(clock_.phase(), p_.foot_loads).arch * p_.arch_fsr_peak_n;
}

const sim::SeaSensorFrame& SeaWorld::sample(double dt_s) {
  return sensors_.sample(plant_.truth(), arch_load_n(), dt_s);
}

}  // namespace talus::world
