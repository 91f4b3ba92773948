// CARE solver (SLICOT SB02MD): A^T X + X A - X G X + Q = 0.
#include "fcs/riccati.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace fcs {
namespace {

// The residual measure the header documents, computed here independently.
double residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& G, const Eigen::MatrixXd& Q,
                const Eigen::MatrixXd& X) {
  const Eigen::MatrixXd AtX = A.transpose() * X, XA = X * A, XGX = X * G * X;
  const Eigen::MatrixXd R = AtX + XA - XGX + Q;
  return R.norm() / (AtX.norm() + XA.norm() + XGX.norm() + Q.norm());
}

Eigen::MatrixXd m1(double v) { return Eigen::MatrixXd::Constant(1, 1, v); }

TEST(SolveCare, ScalarClosedForm) {
  // 2 a x - g x^2 + q = 0, stabilising root x = (a + sqrt(a^2 + g q)) / g (a - g x < 0).
  for (double a : {-3.0, -0.5, 0.0, 0.435, 2.0}) {
    for (double g : {0.1, 1.0, 7.0}) {
      for (double q : {0.01, 1.0, 25.0}) {
        const RiccatiSolution s = solve_care(m1(a), m1(g), m1(q));
        // Written without cancellation for a < 0: (a + s) / g = q / (s - a), s = sqrt(a^2 + g q).
        const double s_ = std::sqrt(a * a + g * q);
        const double x = a > 0 ? (a + s_) / g : q / (s_ - a);
        ASSERT_EQ(s.X.rows(), 1);
        ASSERT_EQ(s.X.cols(), 1);
        EXPECT_NEAR(s.X(0, 0), x, 1e-12 * std::abs(x)) << "a=" << a << " g=" << g << " q=" << q;
        EXPECT_LT(a - g * s.X(0, 0), 0.0);
        EXPECT_LT(s.relative_residual, 1e-12);
      }
    }
  }
}

TEST(SolveCare, DoubleIntegratorClosedForm) {
  // x'' = u, Q = I, R = 1: P = [[sqrt 3, 1], [1, sqrt 3]] (check: A^T P + P A - P b b^T P + I = 0).
  Eigen::MatrixXd A(2, 2), b(2, 1);
  A << 0, 1, 0, 0;
  b << 0, 1;
  const Eigen::MatrixXd G = b * b.transpose();
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
  Eigen::MatrixXd P(2, 2);
  P << std::sqrt(3.0), 1.0, 1.0, std::sqrt(3.0);
  ASSERT_LT(residual(A, G, Q, P), 1e-15);  // the closed form itself is right
  const RiccatiSolution s = solve_care(A, G, Q);
  EXPECT_LE((s.X - P).norm(), 1e-12);
  EXPECT_GT(s.rcond, 0.0);
}

TEST(SolveCare, RandomStabilisableProblems) {
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const int nx = 2 + trial % 5, nu = 1 + trial % 3;
    const Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(nx, nx, [&] { return n(rng); });
    const Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(nx, nu, [&] { return n(rng); });
    const Eigen::MatrixXd C = Eigen::MatrixXd::NullaryExpr(nx, nx, [&] { return n(rng); });
    const Eigen::MatrixXd G = B * B.transpose();
    const Eigen::MatrixXd Q = C.transpose() * C + 0.1 * Eigen::MatrixXd::Identity(nx, nx);
    const RiccatiSolution s = solve_care(A, G, Q);
    SCOPED_TRACE("trial " + std::to_string(trial));
    ASSERT_EQ(s.X.rows(), nx);
    const double r = residual(A, G, Q, s.X);
    EXPECT_LT(r, 1e-9);
    EXPECT_NEAR(s.relative_residual, r, 1e-12 + 0.01 * r);
    EXPECT_NEAR(care_relative_residual(A, G, Q, s.X), r, 1e-14 + 1e-6 * r);
    EXPECT_LE((s.X - s.X.transpose()).norm(), 1e-10 * s.X.norm());
    EXPECT_GT(test::symmetric_eigenvalues(0.5 * (s.X + s.X.transpose())).minCoeff(), 0.0);  // Q > 0: X > 0
    EXPECT_LT(test::spectral_abscissa(A - G * s.X), 0.0);                                   // stabilising
  }
}

TEST(CareResidual, MatchesTheDocumentedFormula) {
  Eigen::MatrixXd A(2, 2), G(2, 2), Q(2, 2), X(2, 2);
  A << 1, 2, -3, 0.5;
  G << 2, 0.5, 0.5, 1;
  Q << 1, 0, 0, 3;
  X << 0.7, 0.1, 0.1, 0.4;
  EXPECT_NEAR(care_relative_residual(A, G, Q, X), residual(A, G, Q, X), 1e-15);
  // X = 0: the residual is Q itself, relative residual exactly 1.
  EXPECT_DOUBLE_EQ(care_relative_residual(A, G, Q, Eigen::MatrixXd::Zero(2, 2)), 1.0);
}

TEST(SolveCare, FailsWithoutAStabilisingSolution) {
  // a = 1, g = 0: the unstable mode cannot be moved, no stabilising X exists.
  try {
    solve_care(m1(1.0), m1(0.0), m1(1.0));
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("SB02MD"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fcs
