#include "talus/adaptive/observer_design.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

namespace talus::adaptive {

std::vector<double> default_observer_poles(int q) {
  switch (q) {
    case 1:
      return {-220.2, -190.4, -190.7};  // Appendix C line 14
    case 2:
      return {-150.0, -175.0, -200.0, -225.0, -250.0};
    case 3:
      return {-140.0, -160.0, -180.0, -200.0, -220.0, -240.0, -260.0};
    default:
      throw std::invalid_argument("observer: q must be 1.." + std::to_string(kMaxQ));
  }
}

namespace {

void check_poles(const std::vector<double>& poles, int n) {
  if (static_cast<int>(poles.size()) != n)
    throw std::invalid_argument("observer: need 2q+1 = " + std::to_string(n) + " poles");
  for (std::size_t i = 0; i < poles.size(); ++i) {
    if (!(poles[i] < 0.0) || !std::isfinite(poles[i]))
      throw std::invalid_argument("observer: poles must be finite and negative (G Hurwitz)");
    for (std::size_t j = 0; j < i; ++j)
      if (std::abs(poles[i] - poles[j]) < 1e-9 * std::max(1.0, std::abs(poles[i])))
        throw std::invalid_argument("observer: poles must be distinct (eq. 4.5 hypothesis)");
  }
}

}  // namespace

ObserverPair design_observer(const ObserverDesignParams& p) {
  if (p.q < 1 || p.q > kMaxQ) throw std::invalid_argument("observer: q must be 1.." + std::to_string(kMaxQ));
  const int n = 2 * p.q + 1;
  const std::vector<double> poles = p.poles_radps.empty() ? default_observer_poles(p.q) : p.poles_radps;
  check_poles(poles, n);

  ObserverPair out;
  out.n = n;
  out.G = MatN::Zero(n, n);
  out.l = VecN::Zero(n);
  if (p.form == ObserverForm::Modal) {
    for (int i = 0; i < n; ++i) {
      out.G(i, i) = poles[i];
      out.l(i) = -poles[i];  // unit DC gain per channel; any l_i != 0 keeps (G, l) controllable
    }
  } else {
    if (p.q > 2)
      throw std::invalid_argument(
          "observer: companion form is numerically unusable for q > 2 (char. polynomial coefficients ~1e16; "
          "computed eigenvalues are not even Hurwitz); use ObserverForm::Modal");
    // Companion: G = shift - e_n k_L, char. poly prod (s - lambda_i) = s^n + c_{n-1} s^{n-1} + ... + c_0,
    // k_L = [c_0 ... c_{n-1}] (what MATLAB place(G, l, poles) returns for this pair, used as G - l K_L).
    Eigen::VectorXd c = Eigen::VectorXd::Zero(n + 1);  // c(k): coefficient of s^k
    c(0) = 1.0;
    for (int i = 0; i < n; ++i) {  // multiply by (s - lambda_i)
      Eigen::VectorXd next = Eigen::VectorXd::Zero(n + 1);
      for (int k = 0; k <= i; ++k) {
        next(k + 1) += c(k);
        next(k) -= poles[i] * c(k);
      }
      c = next;
    }
    for (int i = 0; i + 1 < n; ++i) out.G(i, i + 1) = 1.0;
    for (int j = 0; j < n; ++j) out.G(n - 1, j) = -c(j);
    out.l(n - 1) = 1.0;
  }
  return out;
}

ObserverPair thesis_printed_pair(int q) {
  ObserverPair out;
  std::vector<double> k;
  if (q == 1) k = {7.99e+6, 1.20e+5, 601.3};
  else if (q == 2) k = {5.27e+11, 1.20e+10, 1.10e+10, 49982.0, 1121.0};
  else throw std::invalid_argument("thesis_printed_pair: section 6.1 prints q = 1 and 2 only");
  const int n = static_cast<int>(k.size());
  out.n = n;
  out.G = MatN::Zero(n, n);
  out.l = VecN::Zero(n);
  for (int i = 0; i + 1 < n; ++i) out.G(i, i + 1) = 1.0;
  for (int j = 0; j < n; ++j) out.G(n - 1, j) = -k[j];
  out.l(n - 1) = 1.0;
  return out;
}

Exosystem make_exosystem(const std::vector<double>& omegas) {
  const int q = static_cast<int>(omegas.size());
  const int n = 2 * q + 1;
  Exosystem e;
  e.S = Eigen::MatrixXd::Zero(n, n);
  e.h = Eigen::VectorXd::Zero(n);
  e.h(0) = 1.0;  // constant c
  for (int i = 0; i < q; ++i) {
    const int r = 1 + 2 * i;
    e.S(r, r + 1) = omegas[i];
    e.S(r + 1, r) = -omegas[i];
    e.h(r) = 1.0;
  }
  return e;
}

Eigen::MatrixXd solve_sylvester(const Eigen::MatrixXd& S, const Eigen::MatrixXd& G, const Eigen::MatrixXd& rhs) {
  // vec(M S) = (S^T kron I) vec(M), vec(G M) = (I kron G) vec(M).
  const int n = static_cast<int>(G.rows());
  const int m = static_cast<int>(S.rows());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n * m, n * m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      A.block(i * n, j * n, n, n) += S(j, i) * Eigen::MatrixXd::Identity(n, n);
      if (i == j) A.block(i * n, j * n, n, n) -= G;
    }
  const Eigen::VectorXd b = Eigen::Map<const Eigen::VectorXd>(rhs.data(), n * m);
  const Eigen::VectorXd x = A.fullPivLu().solve(b);
  return Eigen::Map<const Eigen::MatrixXd>(x.data(), n, m);
}

VecN theta_for_frequencies(const ObserverPair& pair, const std::vector<double>& omegas) {
  const int n = pair.n;
  if (static_cast<int>(2 * omegas.size() + 1) != n)
    throw std::invalid_argument("theta_for_frequencies: need q = (n-1)/2 frequencies");
  // theta^T = h^T M^-1 is the unique theta with theta^T (s I - G)^-1 l = 1 at the exosystem
  // eigenvalues s = 0, +-j w_i (apply eq. 4.5 to the eigenvectors of S). Solving these n real
  // conditions with column equilibration is far better conditioned than the Kronecker form of
  // eq. 4.5 for the companion pair (whose M spans ~10 orders of magnitude).
  using C = std::complex<double>;
  const Eigen::MatrixXcd Gc = Eigen::MatrixXd(pair.G).cast<C>();
  const Eigen::VectorXcd lc = Eigen::VectorXd(pair.l).cast<C>();
  Eigen::MatrixXd A(n, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  auto row_at = [&](C s0) -> Eigen::VectorXcd {
    const Eigen::MatrixXcd R = s0 * Eigen::MatrixXcd::Identity(n, n) - Gc;
    return R.fullPivLu().solve(lc);
  };
  A.row(0) = row_at(C(0.0, 0.0)).real().transpose();
  b(0) = 1.0;
  for (std::size_t i = 0; i < omegas.size(); ++i) {
    const Eigen::VectorXcd x = row_at(C(0.0, omegas[i]));
    A.row(1 + 2 * i) = x.real().transpose();  // Re = 1
    A.row(2 + 2 * i) = x.imag().transpose();  // Im = 0
    b(1 + 2 * i) = 1.0;
  }
  Eigen::VectorXd scale(n);
  for (int j = 0; j < n; ++j) scale(j) = std::max(A.col(j).cwiseAbs().maxCoeff(), 1e-300);
  const Eigen::MatrixXd As = A * scale.cwiseInverse().asDiagonal();
  const Eigen::VectorXd y = As.fullPivLu().solve(b);
  VecN out(n);
  out = y.cwiseQuotient(scale);
  return out;
}

double max_real_eigenvalue(const Eigen::MatrixXd& A) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
  return es.eigenvalues().real().maxCoeff();
}

bool is_hurwitz(const Eigen::MatrixXd& A) { return max_real_eigenvalue(A) < 0.0; }

bool is_controllable(const Eigen::MatrixXd& G, const Eigen::VectorXd& l) {
  const int n = static_cast<int>(G.rows());
  Eigen::MatrixXd C(n, n);
  Eigen::VectorXd v = l;
  for (int i = 0; i < n; ++i) {
    C.col(i) = v / std::max(v.norm(), 1e-300);
    v = G * v;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(C);
  const auto& s = svd.singularValues();
  return s(n - 1) > 1e-12 * s(0);
}

}  // namespace talus::adaptive
