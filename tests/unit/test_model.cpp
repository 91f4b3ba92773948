// The ICE101 model (eq. 45-49, SPEC §3, A1, A3).
#include "fcs/model.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace fcs {
namespace {

AircraftModel linear_model() {
  AircraftModel m = ice101_reference_model();
  m.uncertainty_enabled = false;
  m.disturbance_enabled = false;
  return m;
}

// Exact solution of x' = M x + Zg g (g constant) over h: exp of the augmented matrix [[M, Zg g], [0, 0]].
StateVector exact_linear(const AircraftModel& m, const StateVector& x0, const SurfaceVector& g, double h) {
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  A.topLeftCorner<5, 5>() = m.M;
  A.topRightCorner<5, 1>() = m.Z_gamma * g;
  const Eigen::Matrix<double, 6, 6> E = test::expm(A * h);
  Eigen::Matrix<double, 6, 1> z;
  z << x0, 1.0;
  return (E * z).head<5>();
}

const StateVector kX = (StateVector() << 0.1, -0.05, 0.2, -0.1, 0.03).finished();
const SurfaceVector kG = (SurfaceVector() << 0.05, -0.02, 0.01, 0.1, 0.2).finished();

TEST(Model, UncertaintyIsEq49) {
  const AircraftModel m = ice101_reference_model();
  const double a = kX[0], b = kX[1], p = kX[2], q = kX[3], r = kX[4];
  StateVector f;
  f << 0.0, std::pow(std::sin(b), 2), std::sin(a) * std::cos(p), std::pow(std::cos(q), 2),
      0.01 * std::pow(std::sin(q * r), 2);
  f *= -0.12;
  EXPECT_LE((uncertainty(m, kX) - f).norm(), 1e-15);
  // By hand at x = 0: only cos^2 q = 1 survives: f = [0, 0, 0, -0.12, 0].
  EXPECT_LE((uncertainty(m, StateVector::Zero()) - (StateVector() << 0, 0, 0, -0.12, 0).finished()).norm(), 1e-16);
}

TEST(Model, DisturbanceIsEq49) {
  const AircraftModel m = ice101_reference_model();
  const double t = 1.3;
  SurfaceVector d;
  d << 0.35 * std::sin(t), std::cos(kX[0]), 0.1 * std::pow(std::sin(t), 2), std::pow(std::cos(t), 2), 0.0;
  d *= 0.012;
  EXPECT_LE((disturbance(m, kX, t) - d).norm(), 1e-16);
  // By hand at t = 0, alpha = 0: d = 0.012 [0, 1, 0, 1, 0].
  EXPECT_LE((disturbance(m, StateVector::Zero(), 0.0) - (SurfaceVector() << 0, 0.012, 0, 0.012, 0).finished()).norm(),
            1e-17);
}

TEST(Model, StateDerivativeIsEq45AtAHandComputedPoint) {
  const AircraftModel m = ice101_reference_model();
  const double t = 1.3;
  const StateMatrix M = test::paper_M();
  const StateSurfaceMatrix Zg = test::paper_Z_gamma();
  const double a = kX[0], b = kX[1], p = kX[2], q = kX[3], r = kX[4];
  StateVector f;
  f << 0.0, std::pow(std::sin(b), 2), std::sin(a) * std::cos(p), std::pow(std::cos(q), 2),
      0.01 * std::pow(std::sin(q * r), 2);
  f *= -0.12;
  SurfaceVector d;
  d << 0.35 * std::sin(t), std::cos(a), 0.1 * std::pow(std::sin(t), 2), std::pow(std::cos(t), 2), 0.0;
  d *= 0.012;
  const StateVector expected = M * kX + Zg * kG + f + Zg * d;
  EXPECT_LE((state_derivative(m, kX, kG, t) - expected).norm(), 1e-14);

  // Row alpha written out by hand:
  // -0.6344*0.1 + 0.0027*(-0.05) + 0.9871*(-0.1)  (M x)
  // + (-0.0459*0.05 - 0.0459*(-0.02) - 0.0395*0.01 - 0.0133*0.1 - 0.0133*0.2)  (Z_gamma gamma)
  // + 0  (f_delta row alpha)  + Z_gamma row alpha . d
  const double alpha_dot = -0.6344 * 0.1 + 0.0027 * (-0.05) + 0.9871 * (-0.1) +
                           (-0.0459 * 0.05 - 0.0459 * (-0.02) - 0.0395 * 0.01 - 0.0133 * 0.1 - 0.0133 * 0.2) +
                           (-0.0459 * d[0] - 0.0459 * d[1] - 0.0395 * d[2] - 0.0133 * d[3] - 0.0133 * d[4]);
  EXPECT_NEAR(state_derivative(m, kX, kG, t)[0], alpha_dot, 1e-15);

  // With both effects off the model is linear: M x + Z_gamma gamma.
  EXPECT_LE((state_derivative(linear_model(), kX, kG, t) - (M * kX + Zg * kG)).norm(), 1e-15);
  AircraftModel only_f = linear_model();
  only_f.uncertainty_enabled = true;
  EXPECT_LE((state_derivative(only_f, kX, kG, t) - (M * kX + Zg * kG + f)).norm(), 1e-15);
  AircraftModel only_d = linear_model();
  only_d.disturbance_enabled = true;
  EXPECT_LE((state_derivative(only_d, kX, kG, t) - (M * kX + Zg * kG + Zg * d)).norm(), 1e-15);
}

TEST(Model, Rk4AgreesWithTheMatrixExponentialToRk4Accuracy) {
  const AircraftModel m = linear_model();
  const StateVector x0 = kX;
  // One step: RK4 is the degree-4 Taylor polynomial of exp(hA) for a linear system, so the local
  // error is bounded by the Taylor remainder (h ||A||)^5 / 5! * exp(h ||A||) * ||z||, with A the
  // augmented matrix [[M, Z_gamma g], [0, 0]] and z = [x; 1].
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  A.topLeftCorner<5, 5>() = m.M;
  A.topRightCorner<5, 1>() = m.Z_gamma * kG;
  const double normA = test::operator_norm(A);
  const double normz = std::sqrt(x0.squaredNorm() + 1.0);
  for (double h : {1e-3, 1e-2, 5e-2}) {
    const StateVector exact = exact_linear(m, x0, kG, h);
    const double bound = std::pow(h * normA, 5) / 120.0 * std::exp(h * normA) * normz + 1e-15;
    const double err = (rk4_step(m, x0, kG, 0.0, h) - exact).norm();
    EXPECT_LE(err, bound) << "h = " << h;
  }
  // Global error over 1 s falls as h^4: halving h divides it by ~16.
  auto global_error = [&](double h) {
    StateVector x = x0;
    const int n = static_cast<int>(std::lround(1.0 / h));
    for (int k = 0; k < n; ++k) x = rk4_step(m, x, kG, k * h, h);
    return (x - exact_linear(m, x0, kG, 1.0)).norm();
  };
  const double e1 = global_error(0.04), e2 = global_error(0.02);
  EXPECT_GT(e1 / e2, 12.0);
  EXPECT_LT(e1 / e2, 20.0);
  // At 1 ms the error is what h^4 scaling from h = 20 ms predicts (factor 2 slack), i.e. tiny.
  EXPECT_LT(global_error(1e-3), 2.0 * e2 * std::pow(1e-3 / 0.02, 4) + 1e-13);
}

TEST(Model, Rk4StagesAdvanceTimeAndHoldGamma) {
  // A3 on the full model (time-varying disturbance): the classic tableau, written out here.
  const AircraftModel m = ice101_reference_model();
  for (double t : {0.0, 0.7, 12.345}) {
    const double h = 1e-3;
    const StateVector k1 = state_derivative(m, kX, kG, t);
    const StateVector k2 = state_derivative(m, kX + 0.5 * h * k1, kG, t + 0.5 * h);
    const StateVector k3 = state_derivative(m, kX + 0.5 * h * k2, kG, t + 0.5 * h);
    const StateVector k4 = state_derivative(m, kX + h * k3, kG, t + h);
    const StateVector expected = kX + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    EXPECT_LE((rk4_step(m, kX, kG, t, h) - expected).norm(), 1e-15) << "t = " << t;
    Plant plant(m, kX);
    plant.step(kG, t, h);
    EXPECT_EQ(plant.state(), rk4_step(m, kX, kG, t, h));
  }
  // Large h makes a wrong stage time visible: with t frozen at the start the result differs.
  const double h = 0.5, t = 1.0;
  const StateVector k1 = state_derivative(m, kX, kG, t);
  const StateVector k2 = state_derivative(m, kX + 0.5 * h * k1, kG, t + 0.5 * h);
  const StateVector k3 = state_derivative(m, kX + 0.5 * h * k2, kG, t + 0.5 * h);
  const StateVector k4 = state_derivative(m, kX + h * k3, kG, t + h);
  EXPECT_LE((rk4_step(m, kX, kG, t, h) - (kX + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4))).norm(), 1e-14);
}

TEST(Model, OpenLoopHasTheUnstableLateralEigenvalue) {
  const StateMatrix M = ice101_reference_model().M;
  const Eigen::VectorXcd eig = test::eigenvalues(M);
  int unstable = 0;
  double lambda = 0.0;
  for (int i = 0; i < kStates; ++i) {
    if (eig[i].real() > 0) {
      ++unstable;
      lambda = eig[i].real();
      EXPECT_NEAR(eig[i].imag(), 0.0, 1e-12);
    }
  }
  EXPECT_EQ(unstable, 1);
  EXPECT_NEAR(lambda, 0.435, 1e-3);  // SPEC A1
  // It is lateral: [beta, p, r] does not depend on [alpha, q], and that 3x3 block carries it.
  Eigen::Matrix3d lat;
  lat << M(1, 1), M(1, 2), M(1, 4), M(2, 1), M(2, 2), M(2, 4), M(4, 1), M(4, 2), M(4, 4);
  EXPECT_NEAR(test::spectral_abscissa(lat), lambda, 1e-12);
  Eigen::Matrix2d lon;
  lon << M(0, 0), M(0, 3), M(3, 0), M(3, 3);
  EXPECT_LT(test::spectral_abscissa(lon), 0.0);
}

TEST(Model, EffectivenessAndLimitsOfTheReferenceModel) {
  const AircraftModel m = ice101_reference_model();
  EXPECT_EQ(m.effectiveness(), m.Z_gamma.bottomRows<3>());
  // A1: the pinned yaw row.
  EXPECT_EQ(m.Z_gamma.row(4), (Eigen::RowVectorXd(5) << -0.3, 0.3, 0, -1.0, 1.0).finished());
  EXPECT_TRUE(m.uncertainty_enabled);
  EXPECT_TRUE(m.disturbance_enabled);
}

}  // namespace
}  // namespace fcs
