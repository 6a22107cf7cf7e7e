#pragma once
// Design-time pieces of the disturbance representation, thesis section 4.2 (eq. 4.3-4.7) and 6.1.
// Everything here may allocate; nothing here runs per tick.
#include <Eigen/Dense>
#include <vector>

#include "talus/adaptive/types.hpp"

namespace talus::adaptive {

// How (G, l) is parametrised. Both give a Hurwitz G with the requested distinct eigenvalues and a
// controllable pair (G, l) (the conditions under eq. 4.5).
enum class ObserverForm {
  // G = diag(lambda_i), l_i = -lambda_i: every observer channel is a unit-DC-gain first-order
  // low-pass of a_4 d, so zeta and theta are well scaled for any q (default).
  Modal,
  // Thesis section 6.1 / Appendix C line 12-15: G = shift - l k_L, l = e_n, k_L from pole placement
  // (char. polynomial coefficients). Exactly the thesis for q = 1; badly scaled for q >= 2
  // (coefficients grow like |lambda|^n, ~1e16 for q = 3).
  Companion,
};

struct ObserverDesignParams {
  int q = 1;  // distinct frequencies, 1..kMaxQ (dimension 2q+1)
  ObserverForm form = ObserverForm::Modal;
  std::vector<double> poles_radps;  // eigenvalues of G (real, negative, distinct);
                                    // empty -> default_observer_poles(q)
};

struct ObserverPair {
  int n = 0;  // 2q+1
  MatN G;     // n x n, Hurwitz
  VecN l;     // n
};

// Default eigenvalues of G. q = 1: Appendix C line 14 ([-220.2, -190.4, -190.7]).
// q = 2, 3: our choice, evenly spread around the same ~200 rad/s bandwidth (the printed q = 2
// matrix of section 6.1 is not Hurwitz, so there is no thesis value to copy).
std::vector<double> default_observer_poles(int q);

// Build (G, l) from the poles. Throws std::invalid_argument on bad q / poles
// (wrong count, non-negative, repeated) and for the companion form with q = 3.
ObserverPair design_observer(const ObserverDesignParams& p);

// The pair exactly as printed in section 6.1 (q = 1 or 2), kept to document the hazard:
// the printed q = 2 G is NOT Hurwitz (see tests).
ObserverPair thesis_printed_pair(int q);

// Exosystem eq. 4.3-4.4 for a_4 d = c + sum_i g_i sin(w_i t + phi_i):
// S = blkdiag(0, [0 w_1; -w_1 0], ...), h = [1, 1, 0, 1, 0, ...] (observable for distinct w_i > 0).
struct Exosystem {
  Eigen::MatrixXd S;
  Eigen::VectorXd h;
};
Exosystem make_exosystem(const std::vector<double>& omegas_radps);

// Unique solution M of the Sylvester equation eq. 4.5, M S - G M = l h^T (spectra of S, G disjoint).
Eigen::MatrixXd solve_sylvester(const Eigen::MatrixXd& S, const Eigen::MatrixXd& G, const Eigen::MatrixXd& rhs);

// theta^T = h^T M^-1 (below eq. 4.7) for a disturbance with the given frequencies. theta does not
// depend on amplitudes/phases; it is the unique theta with theta^T (sI-G)^-1 l = 1 at s = 0, +-j w_i,
// which is what the adaptive law has to learn. Used for tests, for the blow-up scale, and as an
// optional prior for theta_hat(0).
VecN theta_for_frequencies(const ObserverPair& pair, const std::vector<double>& omegas_radps);

// Largest real part of the eigenvalues of A (Hurwitz <=> < 0).
double max_real_eigenvalue(const Eigen::MatrixXd& A);
bool is_hurwitz(const Eigen::MatrixXd& A);
// rank [l, Gl, ..., G^{n-1} l] == n (numerically, on a column-normalised Krylov matrix).
bool is_controllable(const Eigen::MatrixXd& G, const Eigen::VectorXd& l);

}  // namespace talus::adaptive
