// Controllers (eq. 28-31, SPEC §6, A8, A9) and the Lyapunov function of eq. 35.
#include "fcs/actuator.hpp"
#include "fcs/allocator.hpp"
#include "fcs/controller.hpp"
#include "fcs/design.hpp"
#include "fcs/model.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace fcs {
namespace {

// ---------------------------------------------------------------- RBF network, A8

double a8_center(int j1) { return -2.5 + 6.5 * (j1 - 1) / 63.0; }  // j1 = 1..64

TEST(Rbf, CentresFollowA8) {
  const AdaptiveNnParameters defaults;
  EXPECT_EQ(defaults.rbf_nodes, 64);
  EXPECT_EQ(defaults.rbf_center_min, -2.5);
  EXPECT_EQ(defaults.rbf_center_max, 4.0);
  EXPECT_EQ(defaults.rbf_width_b, 0.25);
  EXPECT_EQ(defaults.k2, 2.5);
  EXPECT_EQ(defaults.adaptation_gain, 5.0);
  EXPECT_EQ(defaults.robust_term, RobustTerm::kSaturation);
  EXPECT_EQ(defaults.boundary_layer_delta, 0.05);

  const RbfNetwork net(64, -2.5, 4.0, 0.25);
  ASSERT_EQ(net.nodes(), 64);
  EXPECT_EQ(net.width(), 0.25);
  for (int j = 0; j < 64; ++j) EXPECT_NEAR(net.center(j), a8_center(j + 1), 1e-15) << "node " << j;
  EXPECT_NEAR(net.center(0), -2.5, 1e-15);
  EXPECT_NEAR(net.center(63), 4.0, 1e-15);
  // Evenly spaced by 6.5 / 63.
  for (int j = 1; j < 64; ++j) EXPECT_NEAR(net.center(j) - net.center(j - 1), 6.5 / 63.0, 1e-14);
}

TEST(Rbf, GaussianOfTheDistanceToTheDiagonalCentre) {
  const RbfNetwork net(64, -2.5, 4.0, 0.25);
  const double b = 0.25;
  Eigen::VectorXd psi;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-3.0, 4.5);
  for (int trial = 0; trial < 50; ++trial) {
    StateVector x;
    for (int i = 0; i < kStates; ++i) x[i] = trial < 25 ? 0.2 * u(rng) : u(rng);
    net.evaluate(x, psi);
    ASSERT_EQ(psi.size(), 64);
    for (int j = 0; j < 64; ++j) {
      const double c = a8_center(j + 1);
      const double expected = std::exp(-(x - StateVector::Constant(c)).squaredNorm() / (2 * b * b));
      ASSERT_NEAR(psi[j], expected, 1e-14) << "node " << j;
      ASSERT_GE(psi[j], 0.0);
      ASSERT_LE(psi[j], 1.0);
    }
  }
}

TEST(Rbf, PsiIsOneAtACentre) {
  const RbfNetwork net(64, -2.5, 4.0, 0.25);
  Eigen::VectorXd psi;
  for (int j : {0, 1, 24, 40, 63}) {
    net.evaluate(StateVector::Constant(net.center(j)), psi);
    EXPECT_EQ(psi[j], 1.0) << "node " << j;
    // A neighbouring node sees ||x - c||^2 = 5 (6.5/63)^2 at distance one spacing.
    const int k = j == 63 ? 62 : j + 1;
    const double s = 6.5 / 63.0;
    EXPECT_NEAR(psi[k], std::exp(-5 * s * s / (2 * 0.0625)), 1e-13);
  }
  // Other sizes obey the same rule.
  const RbfNetwork small(3, -1.0, 1.0, 0.5);
  ASSERT_EQ(small.nodes(), 3);
  EXPECT_NEAR(small.center(1), 0.0, 1e-16);
  small.evaluate(StateVector::Zero(), psi);
  EXPECT_EQ(psi[1], 1.0);
  EXPECT_NEAR(psi[0], std::exp(-5.0 / (2 * 0.25)), 1e-15);
}

// ---------------------------------------------------------------- controller steps

class ControllerTest : public ::testing::Test {
 protected:
  void SetUp() override { design_ = design_controller(ice101_reference_model(), DesignParameters{}); }
  AxisVector v_linear(const StateVector& x, const AxisVector& r) const {
    return design_.G0_inverse * r - design_.k1 * design_.Z1.transpose() * design_.P * x;
  }
  AxisVector eta(const StateVector& x, const AxisVector& r) const {
    return design_.Z1.transpose() * design_.P * (x - design_.reference_state(r));
  }
  ControllerDesign design_;
};

const StateVector kX = (StateVector() << 0.05, -0.02, 0.1, 0.03, -0.01).finished();
const AxisVector kR = (AxisVector() << 5 * kRadPerDeg, 0.0, 10 * kRadPerDeg).finished();

TEST_F(ControllerTest, BaselineIsTheLinearTerm) {
  BaselineController c(design_);
  EXPECT_EQ(c.name(), "baseline");
  ControllerDiagnostics d;
  for (int k = 0; k < 3; ++k) {  // memoryless: the same answer each time
    const AxisVector v = c.step(kX, kR, 1e-3, &d);
    EXPECT_LE((v - v_linear(kX, kR)).norm(), 1e-13);
    EXPECT_LE((d.v_linear - v_linear(kX, kR)).norm(), 1e-13);
  }
  EXPECT_LE((c.step(kX, kR, 1e-3, nullptr) - v_linear(kX, kR)).norm(), 1e-13);
  // At the reference state with matching r, v_L balances the plant: M x_r + Z1 v_L = 0 (eq. 25).
  const StateVector xr = design_.reference_state(kR);
  const StateMatrix M = ice101_reference_model().M;
  EXPECT_LE((M * xr + design_.Z1 * c.step(xr, kR, 1e-3, nullptr)).norm(), 1e-12);
}

TEST_F(ControllerTest, AdaptiveStepFormsVThenUpdatesWeights) {
  for (RobustTerm term : {RobustTerm::kSaturation, RobustTerm::kSign}) {
    AdaptiveNnParameters p;
    p.robust_term = term;
    AdaptiveNnController c(design_, p);
    EXPECT_EQ(c.name(), "adaptive_nn");
    EXPECT_EQ(c.weights().rows(), 64);
    EXPECT_EQ(c.weights().cols(), 3);
    EXPECT_EQ(c.weights().norm(), 0.0);  // W_hat(0) = 0
    const double dt = 1e-3;
    auto robust = [&](const AxisVector& e) {
      AxisVector out;
      for (int i = 0; i < 3; ++i) {
        const double s = term == RobustTerm::kSign ? (e[i] > 0 ? 1.0 : (e[i] < 0 ? -1.0 : 0.0))
                                                   : std::clamp(e[i] / p.boundary_layer_delta, -1.0, 1.0);
        out[i] = -p.k2 * s;
      }
      return out;
    };
    RbfNetwork net(64, -2.5, 4.0, 0.25);
    Eigen::VectorXd psi;
    // Step 1: W_hat = 0, so v_N = 0.
    ControllerDiagnostics d;
    const AxisVector v1 = c.step(kX, kR, dt, &d);
    const AxisVector e1 = eta(kX, kR);
    ASSERT_GT(e1.cwiseAbs().minCoeff(), 1e-6);  // away from sgn(0)
    EXPECT_LE((v1 - (v_linear(kX, kR) + robust(e1))).norm(), 1e-12);
    EXPECT_LE(d.v_nn.norm(), 1e-15);
    EXPECT_LE((d.eta - e1).norm(), 1e-13);
    EXPECT_LE((d.v_robust - robust(e1)).norm(), 1e-12);
    EXPECT_LE((d.v_linear - v_linear(kX, kR)).norm(), 1e-13);
    EXPECT_LE((d.reference_state - design_.reference_state(kR)).norm(), 1e-15);
    // Then forward Euler: W_hat_1 = dt Gamma psi(x) eta^T.
    net.evaluate(kX, psi);
    const Eigen::MatrixXd W1 = dt * p.adaptation_gain * psi * e1.transpose();
    EXPECT_LE((c.weights() - W1).norm(), 1e-13 * std::max(1.0, W1.norm()));
    EXPECT_NEAR(d.weight_norm, W1.norm(), 1e-13);
    // Step 2 at another state: v = v_L - W_hat_1^T psi(x2) + v_Delta.
    const StateVector x2 = kX * 0.5;
    const AxisVector e2 = eta(x2, kR);
    net.evaluate(x2, psi);
    const AxisVector vn2 = W1.transpose() * psi;
    const AxisVector v2 = c.step(x2, kR, dt, &d);
    EXPECT_LE((v2 - (v_linear(x2, kR) - vn2 + robust(e2))).norm(), 1e-12);
    EXPECT_LE((d.v_nn - vn2).norm(), 1e-13);
    EXPECT_LE((c.weights() - (W1 + dt * p.adaptation_gain * psi * e2.transpose())).norm(), 1e-12);
  }
}

TEST_F(ControllerTest, SaturationIsLinearInsideTheBoundaryLayer) {
  AdaptiveNnController c(design_, AdaptiveNnParameters{});
  // Choose x so that eta is small: x = x_r + tiny.
  const StateVector x = design_.reference_state(kR) + StateVector::Constant(1e-5);
  ControllerDiagnostics d;
  c.step(x, kR, 1e-3, &d);
  const AxisVector e = eta(x, kR);
  ASSERT_LT(e.cwiseAbs().maxCoeff(), 0.05);
  EXPECT_LE((d.v_robust - (-2.5 / 0.05) * e).norm(), 1e-12);
  // The sign form is +-k2 there.
  AdaptiveNnParameters sp;
  sp.robust_term = RobustTerm::kSign;
  AdaptiveNnController s(design_, sp);
  s.step(x, kR, 1e-3, &d);
  EXPECT_NEAR(d.v_robust.cwiseAbs().minCoeff(), 2.5, 1e-15);
  EXPECT_NEAR(d.v_robust.cwiseAbs().maxCoeff(), 2.5, 1e-15);
}

TEST_F(ControllerTest, SetWeightsIsUsedByTheNextStep) {
  AdaptiveNnController c(design_, AdaptiveNnParameters{});
  Eigen::MatrixXd W = Eigen::MatrixXd::Constant(64, 3, 0.01);
  c.set_weights(W);
  ControllerDiagnostics d;
  c.step(kX, kR, 1e-3, &d);
  Eigen::VectorXd psi;
  c.network().evaluate(kX, psi);
  EXPECT_LE((d.v_nn - W.transpose() * psi).norm(), 1e-14);
}

// ---------------------------------------------------------------- Lyapunov function, eq. 35

// With f_Delta = 0, d = 0, no nonlinearity (phi = 1, W = I) and limits that never bind, the loop is
// x' = M x + Z_gamma Z^+ v = M x + Z1 v exactly, so W* = 0 and eq. 36-42 give
//   V' = -1/2 e^T J e - 1/2 k1 |eta|^2 + eta^T v_Delta <= -1/2 |e|^2       (J = I).
// The run is discrete: v_k and gamma_k are held over the RK4 step, W_hat is forward-Euler. Over one
// step V_{k+1} - V_k = dt V'_k + (second-order terms) + O(dt^3), where the second-order terms are
//   1/2 dt^2 (e'^T P e' + e^T P e'')  from the state part (e'' = M e' with gamma held, linear plant),
//   1/2 dt^2 Gamma |psi|^2 |eta|^2     from the Euler step of W_hat (exact: quadratic in dW).
// So the test allows V to rise by at most twice these second-order terms (the factor 2 covers the
// third-order rest, which is smaller by dt ||M|| ~ 1e-2) plus rounding; the first-order part must
// be the non-positive V' of the proof.
struct LyapunovCase {
  StateVector x0;
  AxisVector r;
};

class Lyapunov : public ::testing::TestWithParam<LyapunovCase> {};

TEST_P(Lyapunov, DoesNotIncreaseWithoutDisturbanceOrNonlinearity) {
  AircraftModel model = ice101_reference_model();
  model.uncertainty_enabled = false;
  model.disturbance_enabled = false;
  for (auto& l : model.limits) {
    l.position_min_rad = -1e3;
    l.position_max_rad = 1e3;
    l.rate_limit_rad_s = 1e9;
  }
  DesignParameters dp;  // phi = 1, B = I, k1 = 1.5, J = I
  const ControllerDesign design = design_controller(model, dp);
  AdaptiveNnParameters ap;  // saturation robust term (A9 default)
  ap.robust_term = RobustTerm::kSaturation;
  AdaptiveNnController ctrl(design, ap);
  WeightedPseudoInverse alloc(model.effectiveness(), SurfaceVector::Ones());
  ActuatorPreset none;
  none.kind = NonlinearityKind::kNone;
  none.slope = 1.0;
  ActuatorBank bank(model.limits, none);
  Plant plant(model, GetParam().x0);

  const AxisVector r = GetParam().r;
  const StateVector xr = design.reference_state(r);
  const StateMatrix& P = design.P;
  const double gamma = ap.adaptation_gain;
  auto V = [&](const StateVector& x, const Eigen::MatrixXd& W) {
    const StateVector e = x - xr;
    return 0.5 * e.dot(P * e) + 0.5 * (W.transpose() * W).trace() / gamma;  // W* = 0, Gamma = gamma I
  };

  const double dt = 1e-3;
  const int steps = 8000;
  const double V0 = V(plant.state(), ctrl.weights());
  ASSERT_GT(V0, 0.0);
  double V_prev = V0;
  Eigen::VectorXd psi;
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    const StateVector x = plant.state();
    const StateVector e = x - xr;
    const AxisVector eta = design.Z1.transpose() * P * e;
    ctrl.network().evaluate(x, psi);

    ControllerDiagnostics diag;
    const AxisVector v = ctrl.step(x, r, dt, &diag);
    const AllocationResult a = alloc.allocate(v, AllocationBounds{});
    const SurfaceVector g = bank.step(a.u, t, dt);
    ASSERT_LE((g - a.u).norm(), 1e-12 * std::max(1.0, a.u.norm())) << "limits must not bind, k = " << k;
    plant.step(g, t, dt);

    // First-order term of the proof, computed here from eta (not from the controller's diagnostics).
    AxisVector v_delta;
    for (int i = 0; i < 3; ++i) v_delta[i] = -ap.k2 * std::clamp(eta[i] / ap.boundary_layer_delta, -1.0, 1.0);
    const double Vdot = -0.5 * e.squaredNorm() - 0.5 * design.k1 * eta.squaredNorm() + eta.dot(v_delta);
    const StateVector edot = model.M * x + model.Z_gamma * g;  // x_r is constant
    const StateVector eddot = model.M * edot;
    const double second = 0.5 * dt * dt * (edot.dot(P * edot) + std::abs(e.dot(P * eddot))) +
                          0.5 * dt * dt * gamma * psi.squaredNorm() * eta.squaredNorm();
    const double V_next = V(plant.state(), ctrl.weights());
    const double rounding = 1e-14 * V_prev + 1e-18;
    const double rise = V_next - V_prev;
    ASSERT_LE(rise, 2.0 * second + rounding) << "V increased at k = " << k << ": " << V_prev << " -> " << V_next;
    // Stronger: the change is the proof's dt V' (<= -dt |e|^2 / 2) up to the same second-order slack.
    ASSERT_LE(rise, dt * Vdot + 2.0 * second + rounding) << "k = " << k;
    V_prev = V_next;
  }
  // Over the run V went down (e(0) != 0, so the integral of -|e|^2 / 2 is strictly negative).
  EXPECT_LT(V_prev, V0);
}

INSTANTIATE_TEST_SUITE_P(
    Runs, Lyapunov,
    ::testing::Values(
        LyapunovCase{(StateVector() << 2 * kRadPerDeg, -1 * kRadPerDeg, 5 * kRadPerDeg, -2 * kRadPerDeg, 1 * kRadPerDeg)
                         .finished(),
                     AxisVector::Zero()},
        LyapunovCase{
            (StateVector() << -3 * kRadPerDeg, 2 * kRadPerDeg, -10 * kRadPerDeg, 0, -2 * kRadPerDeg).finished(),
            (AxisVector() << 1 * kRadPerDeg, 0.0, 2 * kRadPerDeg).finished()}),
    [](const ::testing::TestParamInfo<LyapunovCase>& p) {
      return std::string(p.index == 0 ? "zero_reference" : "constant_reference");
    });

}  // namespace
}  // namespace fcs
