#include "talus/laws/stride_plan.hpp"

#include <cmath>

namespace talus::laws {
namespace {
constexpr double kTwoPi = 6.283185307179586;
}

HeelReference stride_plan_offset(const StridePlan& p, double phase, double period_s) noexcept {
  HeelReference d;
  if (!p.enabled || !(period_s > 0.0)) return d;
  d.z_m = p.coefficients[0];
  const double th = kTwoPi * (phase - std::floor(phase));
  const double c1 = std::cos(th), s1 = std::sin(th);
  double c = 1.0, s = 0.0;  // cos / sin of j th by the angle-sum recurrence
  for (int j = 1; j <= p.harmonics; ++j) {
    const double cn = c * c1 - s * s1;
    s = s * c1 + c * s1;
    c = cn;
    const double a = p.coefficients[2 * j - 1], b = p.coefficients[2 * j];
    const double w = kTwoPi * j / period_s;  // d/dt of j th
    const double v0 = a * c + b * s;         // the term, and its derivative's quadrature partner
    const double v1 = -a * s + b * c;
    d.z_m += v0;
    d.dz_mps += w * v1;
    d.d2z_mps2 -= w * w * v0;
    d.d3z_mps3 -= w * w * w * v1;
    d.d4z_mps4 += w * w * w * w * v0;
  }
  return d;
}

HeelReference apply_stride_plan(const StridePlan& p, const HeelReference& r, double phase, double period_s) noexcept {
  if (!p.enabled) return r;
  const HeelReference d = stride_plan_offset(p, phase, period_s);
  return {r.z_m + d.z_m, r.dz_mps + d.dz_mps, r.d2z_mps2 + d.d2z_mps2, r.d3z_mps3 + d.d3z_mps3,
          r.d4z_mps4 + d.d4z_mps4};
}

bool fit_stride_plan(StridePlan& p, const double* v, int n, int harmonics) noexcept {
  if (n < 4 || harmonics < 0 || harmonics > kMaxPlanHarmonics || 2 * harmonics >= n) return false;
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  for (double& c : p.coefficients) c = 0.0;
  // On a uniform grid the harmonics below n / 2 are orthogonal: least squares = the DFT.
  for (int i = 0; i < n; ++i) p.coefficients[0] += v[i] / n;
  for (int j = 1; j <= harmonics; ++j) {
    double a = 0.0, b = 0.0;
    for (int i = 0; i < n; ++i) {
      const double th = kTwoPi * j * static_cast<double>(i) / n;
      a += v[i] * std::cos(th);
      b += v[i] * std::sin(th);
    }
    p.coefficients[2 * j - 1] = 2.0 * a / n;
    p.coefficients[2 * j] = 2.0 * b / n;
  }
  p.harmonics = harmonics;
  return true;
}

}  // namespace talus::laws
