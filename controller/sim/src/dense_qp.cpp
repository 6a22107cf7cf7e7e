#include "talus/simrun/dense_qp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace talus::simrun {

DenseQp::DenseQp(Eigen::MatrixXd P, Eigen::MatrixXd A, Eigen::VectorXd l, Eigen::VectorXd u, DenseQpSettings s)
    : P_(std::move(P)), A_(std::move(A)), s_(s), rho_(s.rho) {
  const auto n = P_.rows();
  if (P_.cols() != n || A_.cols() != n) throw std::invalid_argument("DenseQp: P and A do not agree in size");
  set_bounds(std::move(l), std::move(u));
  factor();
}

void DenseQp::set_bounds(Eigen::VectorXd l, Eigen::VectorXd u) {
  if (l.size() != A_.rows() || u.size() != A_.rows()) throw std::invalid_argument("DenseQp: l and u do not match A");
  if ((l.array() > u.array()).any()) throw std::invalid_argument("DenseQp: a lower bound is above its upper bound");
  l_ = std::move(l);
  u_ = std::move(u);
}

void DenseQp::factor() {
  Eigen::MatrixXd K = P_;
  K.diagonal().array() += s_.sigma;
  K.noalias() += rho_ * A_.transpose() * A_;
  kkt_.compute(K);
  if (kkt_.info() != Eigen::Success)
    throw std::runtime_error("DenseQp: P + sigma I + rho A'A is not positive definite");
}

DenseQpResult DenseQp::solve(const Eigen::VectorXd& q, const DenseQpResult* warm) {
  const auto n = P_.rows(), m = A_.rows();
  if (q.size() != n) throw std::invalid_argument("DenseQp: q has the wrong size");
  DenseQpResult r;
  const bool use_warm = warm && warm->x.size() == n && warm->z.size() == m && warm->y.size() == m;
  r.x = use_warm ? warm->x : Eigen::VectorXd::Zero(n);
  r.z = use_warm ? warm->z : Eigen::VectorXd::Zero(m);
  r.y = use_warm ? warm->y : Eigen::VectorXd::Zero(m);
  Eigen::VectorXd xt(n), zt(m), z_relaxed(m), Ax(m), Px(n), Aty(n);
  for (int k = 1; k <= s_.max_iterations; ++k) {
    // OSQP Algorithm 1, steps 3-7 (the reduced KKT system, solved by the cached factor).
    xt = kkt_.solve(s_.sigma * r.x - q + A_.transpose() * (rho_ * r.z - r.y));
    zt.noalias() = A_ * xt;
    r.x = s_.alpha * xt + (1.0 - s_.alpha) * r.x;
    z_relaxed = s_.alpha * zt + (1.0 - s_.alpha) * r.z;
    const Eigen::VectorXd z_new = (z_relaxed + r.y / rho_).cwiseMax(l_).cwiseMin(u_);
    r.y += rho_ * (z_relaxed - z_new);
    r.z = z_new;
    r.iterations = k;
    if (k % 10 != 0 && k != s_.max_iterations) continue;
    // Termination (OSQP §3.4): residuals against tolerances scaled by the iterates.
    Ax.noalias() = A_ * r.x;
    Px.noalias() = P_ * r.x;
    Aty.noalias() = A_.transpose() * r.y;
    r.primal_residual = (Ax - r.z).lpNorm<Eigen::Infinity>();
    r.dual_residual = (Px + q + Aty).lpNorm<Eigen::Infinity>();
    const double scale_p = std::max(Ax.lpNorm<Eigen::Infinity>(), r.z.lpNorm<Eigen::Infinity>());
    const double scale_d =
        std::max({Px.lpNorm<Eigen::Infinity>(), Aty.lpNorm<Eigen::Infinity>(), q.lpNorm<Eigen::Infinity>()});
    if (r.primal_residual <= s_.eps_abs + s_.eps_rel * scale_p &&
        r.dual_residual <= s_.eps_abs + s_.eps_rel * scale_d) {
      r.converged = true;
      return r;
    }
    if (k % s_.rho_interval == 0 && scale_p > 0.0 && scale_d > 0.0 && r.dual_residual > 0.0) {
      // Adaptive rho (OSQP §5.2): balance the normalised residuals; refactor on a 5x change
      // (y is independent of rho in this form, so the iterates carry over).
      const double ratio = std::sqrt((r.primal_residual / scale_p) / (r.dual_residual / scale_d));
      const double rho_new = std::clamp(rho_ * ratio, 1e-6, 1e6);
      if (rho_new > 5.0 * rho_ || rho_new < 0.2 * rho_) {
        rho_ = rho_new;
        factor();
      }
    }
  }
  return r;
}

}  // namespace talus::simrun
