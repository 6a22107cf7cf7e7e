#pragma once
// The ankle terms of IFAC 2024 eq. 1 (f and G) with their potentials, shared by the plant, the
// virtual human's feedforward and the tests. Talus angle convention: q dorsiflexion positive.
#include "talus/cable_plant/params.hpp"

namespace talus::cable_plant {

// Elastic part of f: the paper's K1 exp(-K2 p)(p - K3) in the plantarflexion-positive angle
// p = -q, mapped to Talus coordinates: f_el(q) = -f_paper(-q) = K1 exp(K2 q)(q + K3)  [N m].
double passive_elastic_nm(const AnkleParams& a, double q_rad);
// Damping part of f: B1 tanh(B2 q') + B3 q'  (eq. 1 with the q'' typo read as q').  [N m]
double passive_damping_nm(const AnkleParams& a, double qd_radps);
// f(q, q') = f_el + f_d (eq. 1).
double passive_moment_nm(const AnkleParams& a, double q_rad, double qd_radps);
// G(q) = m g l sin(q - q_g0)  (eq. 1 with the missing l restored).
double gravity_moment_nm(const AnkleParams& a, double q_rad);

// Potentials with d/dq U = f_el and d/dq U = G (for energy bookkeeping).
double passive_potential_j(const AnkleParams& a, double q_rad);
double gravity_potential_j(const AnkleParams& a, double q_rad);

// Angle where f_el(q) + G(q) + bias = 0 (static equilibrium without cable and human), by
// bisection on [lo, hi]; returns NaN if the bracket holds no sign change.
double static_equilibrium_rad(const AnkleParams& a, double bias_nm = 0.0, double lo_rad = -1.2, double hi_rad = 0.8);

}  // namespace talus::cable_plant
