#pragma once
// A dense convex quadratic programme, solved by ADMM as OSQP does (Stellato et al., "OSQP: an
// operator splitting solver for quadratic programs", Math. Prog. Comp. 12, 2020, Algorithm 1
// with its adaptive rho and termination criteria):
//   minimise 1/2 x'Px + q'x  subject to  l <= Ax <= u.
// For offline studies of a few thousand variables (talus-sim's tracking floor), not for the
// control loop: it allocates and factors dense matrices.
#include <Eigen/Dense>

namespace talus::simrun {

struct DenseQpSettings {
  double eps_abs = 1e-5, eps_rel = 1e-5;  // OSQP's termination tolerances
  int max_iterations = 20000;
  double sigma = 1e-6, alpha = 1.6;  // OSQP defaults
  double rho = 0.1;                  // initial step; adapted every rho_interval iterations
  int rho_interval = 50;
};

struct DenseQpResult {
  Eigen::VectorXd x, z, y;  // primal, constraint values Ax, duals (warm start for the next solve)
  bool converged = false;
  int iterations = 0;
  double primal_residual = 0.0, dual_residual = 0.0;
};

class DenseQp {
 public:
  // P symmetric positive semi-definite (n x n), A (m x n), l <= u (m).
  DenseQp(Eigen::MatrixXd P, Eigen::MatrixXd A, Eigen::VectorXd l, Eigen::VectorXd u, DenseQpSettings s = {});

  // Solves for this q, from `warm` when it has the right sizes (else from zero).
  DenseQpResult solve(const Eigen::VectorXd& q, const DenseQpResult* warm = nullptr);

  // New bounds for the same P and A (the factor is kept).
  void set_bounds(Eigen::VectorXd l, Eigen::VectorXd u);

 private:
  void factor();

  Eigen::MatrixXd P_, A_;
  Eigen::VectorXd l_, u_;
  DenseQpSettings s_;
  double rho_;
  Eigen::LLT<Eigen::MatrixXd> kkt_;  // P + sigma I + rho A'A
};

}  // namespace talus::simrun
