#pragma once
// Fixed-capacity linear-algebra types and the plant model shared by the adaptive law.
#include <Eigen/Core>

namespace talus::adaptive {

// Largest number of distinct disturbance frequencies q supported (thesis Assumption 2).
// The observer dimension is n = 2q + 1 <= kMaxDim. Storage is inline (no heap), sizes are
// set at design time, so step() never allocates.
inline constexpr int kMaxQ = 3;
inline constexpr int kMaxDim = 2 * kMaxQ + 1;

using VecN = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxDim, 1>;
using RowN = Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxDim>;
using MatN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxDim, kMaxDim>;

// Two-mass series-elastic model, thesis eq. 4.1-4.2 (defaults: thesis section 6.1).
struct PlantModel {
  double m1_kg = 0.5;     // transmission mass (ball-screw nut + coupling)
  double m2_kg = 0.5;     // lumped foot/heel mass
  double k_npm = 26.0e3;  // series spring
  double g_mps2 = 9.81;
  // Appendix C naming: a_1 = k/m1, a_2 = 1/m1, a_3 = k/m2, a_4 = 1/m2.
  // (The text after eq. 4.25 says a_1 = 1/m1; eq. 4.21 and the code need k/m1.)
  double a1() const { return k_npm / m1_kg; }
  double a2() const { return 1.0 / m1_kg; }
  double a3() const { return k_npm / m2_kg; }
  double a4() const { return 1.0 / m2_kg; }
};

// What the law reads each tick (thesis Assumption 1). Index 1 = transmission (z_t), 2 = heel (z_h),
// vertical, upwards positive, as in eq. 4.1-4.2.
struct SeaMeasurement {
  double x1_m = 0.0;    // z_t
  double v1_mps = 0.0;  // dz_t/dt
  double x2_m = 0.0;    // z_h
  double v2_mps = 0.0;  // dz_h/dt
};

// Heel reference z_href and its derivatives up to 4th order (eq. 4.21 needs d^4 z_href/dt^4).
struct HeelReference {
  double z_m = 0.0;
  double dz_mps = 0.0;
  double d2z_mps2 = 0.0;
  double d3z_mps3 = 0.0;
  double d4z_mps4 = 0.0;
};

}  // namespace talus::adaptive
