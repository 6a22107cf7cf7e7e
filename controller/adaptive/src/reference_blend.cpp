#include "talus/adaptive/reference_blend.hpp"

#include <cmath>

namespace talus::adaptive {

void smoothstep9(double tau, double o[5]) {
  if (tau <= 0.0) {
    o[0] = o[1] = o[2] = o[3] = o[4] = 0.0;
    return;
  }
  if (tau >= 1.0) {
    o[0] = 1.0;
    o[1] = o[2] = o[3] = o[4] = 0.0;
    return;
  }
  const double t = tau, t2 = t * t, t3 = t2 * t, t4 = t3 * t, t5 = t4 * t;
  const double t6 = t5 * t, t7 = t6 * t, t8 = t7 * t, t9 = t8 * t;
  o[0] = 126 * t5 - 420 * t6 + 540 * t7 - 315 * t8 + 70 * t9;
  o[1] = 630 * t4 - 2520 * t5 + 3780 * t6 - 2520 * t7 + 630 * t8;
  o[2] = 2520 * t3 - 12600 * t4 + 22680 * t5 - 17640 * t6 + 5040 * t7;
  o[3] = 7560 * t2 - 50400 * t3 + 113400 * t4 - 105840 * t5 + 35280 * t6;
  o[4] = 15120 * t - 151200 * t2 + 453600 * t3 - 529200 * t4 + 211680 * t5;
}

double ReferenceBlend::weight(double t_s) const {
  if (!(T_ > 0.0)) return 1.0;
  double s[5];
  smoothstep9(t_s / T_, s);
  return s[0];
}

HeelReference ReferenceBlend::apply(const HeelReference& r, double t) const {
  if (!(T_ > 0.0) || t >= T_) return r;
  double s[5];
  smoothstep9(t / T_, s);
  double inv = 1.0 / T_;
  for (int k = 1; k < 5; ++k, inv /= T_) s[k] *= inv;  // d^k/dt^k = d^k/dtau^k / T^k
  // Start trajectory r_s = z0 + E(t/tau) c(t), c = Taylor quartic without the constant (Leibniz).
  const double tt = t < 0.0 ? 0.0 : t;
  const double t2 = tt * tt, t3 = t2 * tt, t4 = t3 * tt;
  const double v = s0_.v_mps, a = s0_.a_mps2, j = s0_.j_mps3, sn = s0_.s_mps4;
  const double cub[5] = {v * tt + 0.5 * a * t2 + j * t3 / 6.0 + sn * t4 / 24.0,
                         v + a * tt + 0.5 * j * t2 + sn * t3 / 6.0, a + j * tt + 0.5 * sn * t2, j + sn * tt, sn};
  // E(y) = e^-y (1 + y + y^2/2 + y^3/6 + y^4/24), dE/dy = -e^-y y^4/24; derivatives in t.
  const double y = tt / tau_, ey = std::exp(-y), y2 = y * y, y3 = y2 * y, y4 = y3 * y;
  const double E[5] = {ey * (1 + y + y2 / 2 + y3 / 6 + y4 / 24), -ey * y4 / 24 / tau_,
                       -ey * (4 * y3 - y4) / 24 / (tau_ * tau_),
                       -ey * (12 * y2 - 8 * y3 + y4) / 24 / (tau_ * tau_ * tau_),
                       -ey * (24 * y - 36 * y2 + 12 * y3 - y4) / 24 / (tau_ * tau_ * tau_ * tau_)};
  static constexpr double kBinomial[5][5] = {
      {1, 0, 0, 0, 0}, {1, 1, 0, 0, 0}, {1, 2, 1, 0, 0}, {1, 3, 3, 1, 0}, {1, 4, 6, 4, 1}};
  double rs[5];
  for (int k = 0; k < 5; ++k) {
    double acc = 0.0;
    for (int j = 0; j <= k; ++j) acc += kBinomial[k][j] * E[j] * cub[k - j];
    rs[k] = acc;
  }
  rs[0] += s0_.z_m;
  const double rt[5] = {r.z_m, r.dz_mps, r.d2z_mps2, r.d3z_mps3, r.d4z_mps4};
  double dlt[5];
  for (int k = 0; k < 5; ++k) dlt[k] = rt[k] - rs[k];
  double out[5];
  for (int k = 0; k < 5; ++k) {  // Leibniz: (s * dlt)^(k)
    double acc = rs[k];
    for (int j = 0; j <= k; ++j) acc += kBinomial[k][j] * s[j] * dlt[k - j];
    out[k] = acc;
  }
  return HeelReference{out[0], out[1], out[2], out[3], out[4]};
}

}  // namespace talus::adaptive
