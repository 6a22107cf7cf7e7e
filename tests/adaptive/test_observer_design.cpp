// (G, l) design, Sylvester eq. 4.5 and theta^T = h^T M^-1 (thesis section 4.2, 6.1).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <complex>

#include "talus/adaptive/observer_design.hpp"

using namespace talus::adaptive;

namespace {
std::vector<double> freqs(int q) {
  std::vector<double> w;
  for (int i = 1; i <= q; ++i) w.push_back(2.0 * M_PI * (0.7 + 1.3 * i));
  return w;
}
}  // namespace

TEST(ObserverDesign, DesignedPairsAreHurwitzControllableWithRequestedPoles) {
  for (ObserverForm form : {ObserverForm::Modal, ObserverForm::Companion}) {
    for (int q = 1; q <= kMaxQ; ++q) {
      ObserverDesignParams p;
      p.q = q;
      p.form = form;
      if (form == ObserverForm::Companion && q == 3) {
        EXPECT_THROW(design_observer(p), std::invalid_argument);  // numerically not Hurwitz at n = 7
        continue;
      }
      const ObserverPair pr = design_observer(p);
      ASSERT_EQ(pr.n, 2 * q + 1);
      const Eigen::MatrixXd G = pr.G;
      Eigen::EigenSolver<Eigen::MatrixXd> es(G, false);
      const std::vector<double> want = default_observer_poles(q);
      for (int i = 0; i < pr.n; ++i) {
        const auto ev = es.eigenvalues()(i);
        EXPECT_LT(ev.real(), -100.0) << "q=" << q << " form=" << int(form);  // every eigenvalue, with margin
        double best = 1e300;
        for (double w : want) best = std::min(best, std::abs(ev - std::complex<double>(w, 0.0)));
        // companion eigenvalues of a degree-7 polynomial are ill-conditioned; modal are exact
        EXPECT_LT(best, form == ObserverForm::Modal ? 1e-9 : (q == 2 ? 10.0 : 1e-3)) << "q=" << q;
      }
      EXPECT_TRUE(is_hurwitz(G));
      EXPECT_TRUE(is_controllable(G, Eigen::VectorXd(pr.l))) << "q=" << q;
    }
  }
}

TEST(ObserverDesign, AppendixCPairMatchesSection61PrintedQ1) {
  ObserverDesignParams p;
  p.q = 1;
  p.form = ObserverForm::Companion;
  const ObserverPair ours = design_observer(p);  // place(G, l, [-220.2 -190.4 -190.7])
  const ObserverPair printed = thesis_printed_pair(1);
  for (int j = 0; j < 3; ++j)
    EXPECT_NEAR(ours.G(2, j), printed.G(2, j), 0.005 * std::abs(printed.G(2, j))) << j;  // printed to 3 digits
  EXPECT_TRUE(is_hurwitz(Eigen::MatrixXd(printed.G)));
}

TEST(ObserverDesign, PrintedQ2PairIsNotHurwitz) {
  // Known hazard: section 6.1's q = 2 G (char. poly s^5 + 1121 s^4 + 49982 s^3 + 1.1e10 s^2 + ...)
  // fails Routh-Hurwitz (1121 * 49982 < 1.1e10).
  const ObserverPair printed = thesis_printed_pair(2);
  EXPECT_GT(max_real_eigenvalue(Eigen::MatrixXd(printed.G)), 0.0);
  EXPECT_FALSE(is_hurwitz(Eigen::MatrixXd(printed.G)));
}

TEST(ObserverDesign, SylvesterResidualAndThetaInterpolation) {
  for (ObserverForm form : {ObserverForm::Modal, ObserverForm::Companion}) {
    for (int q = 1; q <= kMaxQ; ++q) {
      if (form == ObserverForm::Companion && q == 3) continue;  // rejected, see above
      ObserverDesignParams p;
      p.q = q;
      p.form = form;
      const ObserverPair pr = design_observer(p);
      const Exosystem ex = make_exosystem(freqs(q));
      const Eigen::MatrixXd G = pr.G;
      const Eigen::VectorXd l = pr.l;
      const Eigen::MatrixXd rhs = l * ex.h.transpose();
      const Eigen::MatrixXd M = solve_sylvester(ex.S, G, rhs);
      const double res = (M * ex.S - G * M - rhs).norm() / std::max(1.0, rhs.norm() + (G * M).norm());
      EXPECT_LT(res, 1e-10) << "q=" << q;
      if (form == ObserverForm::Modal ||
          q == 1) {  // invertible (eq. 4.5 claim); companion q = 2 is too badly scaled to tell
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(M);
        EXPECT_GT(svd.singularValues()(pr.n - 1), 1e-12 * svd.singularValues()(0)) << "q=" << q;
      }
      // theta^T (s I - G)^-1 l = 1 at the exosystem eigenvalues 0, +-j w_i: a_4 d = theta^T tau exactly.
      const VecN th = theta_for_frequencies(pr, freqs(q));
      std::vector<std::complex<double>> pts{0.0};
      for (double w : freqs(q)) pts.emplace_back(0.0, w);
      for (auto s0 : pts) {
        const Eigen::MatrixXcd R = s0 * Eigen::MatrixXcd::Identity(pr.n, pr.n) - G.cast<std::complex<double>>();
        const Eigen::VectorXcd x = R.fullPivLu().solve(l.cast<std::complex<double>>());
        const std::complex<double> H = Eigen::VectorXd(th).cast<std::complex<double>>().dot(x);
        EXPECT_NEAR(H.real(), 1.0, 1e-8) << "q=" << q << " s=" << s0;
        EXPECT_NEAR(H.imag(), 0.0, 1e-8) << "q=" << q << " s=" << s0;
      }
    }
  }
}

TEST(ObserverDesign, RejectsInvalidConfigurations) {
  ObserverDesignParams p;
  p.q = 0;
  EXPECT_THROW(design_observer(p), std::invalid_argument);
  p.q = kMaxQ + 1;
  EXPECT_THROW(design_observer(p), std::invalid_argument);
  p.q = 1;
  p.poles_radps = {-100, -100, -200};  // repeated
  EXPECT_THROW(design_observer(p), std::invalid_argument);
  p.poles_radps = {-100, 5, -200};  // not Hurwitz
  EXPECT_THROW(design_observer(p), std::invalid_argument);
  p.poles_radps = {-100, -200};  // wrong count
  EXPECT_THROW(design_observer(p), std::invalid_argument);
}
