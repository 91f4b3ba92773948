// Controller design (eq. 16-25, SPEC §6, A2, A6, A7) on the ICE101 model.
#include "fcs/design.hpp"
#include "fcs/model.hpp"
#include "fcs/riccati.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <string>

namespace fcs {
namespace {

struct DesignCase {
  double slope;
  double k1;
  SurfaceVector B;
  StateVector J;
};

// Eq. 22 residual, computed here: ||M^T P + P M - k1 P Z1 Z1^T P + J|| relative to its terms.
double eq22_relative_residual(const StateMatrix& M, const StateAxisMatrix& Z1, double k1, const StateMatrix& J,
                              const StateMatrix& P) {
  const StateMatrix a = M.transpose() * P, b = P * M, c = k1 * P * Z1 * Z1.transpose() * P;
  return (a + b - c + J).norm() / (a.norm() + b.norm() + c.norm() + J.norm());
}

class Design : public ::testing::TestWithParam<DesignCase> {
 protected:
  void SetUp() override {
    model_ = ice101_reference_model();
    params_.k1 = GetParam().k1;
    params_.actuator_slope = GetParam().slope;
    params_.allocation_B_diagonal = GetParam().B;
    params_.J_diagonal = GetParam().J;
    d_ = design_controller(model_, params_);
  }
  AircraftModel model_;
  DesignParameters params_;
  ControllerDesign d_;
};

TEST_P(Design, EffectivenessAndVirtualInputMatrices) {
  const StateSurfaceMatrix Zg = model_.Z_gamma;
  const EffectivenessMatrix Z = Zg.bottomRows<3>();  // A2: rows p, q, r
  EXPECT_EQ(d_.Z, Z);
  EXPECT_EQ(model_.effectiveness(), Z);
  // Z_nu Z equals Z_gamma on rows p, q, r (A2)...
  const StateSurfaceMatrix ZnuZ = d_.Z_nu * d_.Z;
  EXPECT_LE((ZnuZ.bottomRows<3>() - Zg.bottomRows<3>()).norm(), 1e-12);
  // ... and is the least-squares fit on the other rows: the misfit is orthogonal to Z's row space.
  EXPECT_LE(((ZnuZ - Zg) * Z.transpose()).norm(), 1e-12);
  // Z_nu = Z_gamma Z^+ with Z^+ = Z^T (Z Z^T)^-1.
  const StateAxisMatrix expected = Zg * Z.transpose() * (Z * Z.transpose()).inverse();
  EXPECT_LE((d_.Z_nu - expected).norm(), 1e-12);
  EXPECT_LE((model_.virtual_input_matrix() - expected).norm(), 1e-12);
}

TEST_P(Design, Z0IsSlopeTimesIdentityAndZ1IsZnuZ0) {
  // Eq. 16 with phi = slope I: Z phi W Z^T (Z W Z^T)^-1 = slope I for any W.
  const double slope = GetParam().slope;
  EXPECT_LE((d_.Z0 - slope * AxisMatrix::Identity()).norm(), 1e-12);
  EXPECT_LE((d_.Z1 - d_.Z_nu * d_.Z0).norm(), 1e-12);
  EXPECT_EQ(d_.k1, GetParam().k1);
}

TEST_P(Design, RiccatiSolutionIsAccurateSymmetricPositiveDefinite) {
  const StateMatrix J = GetParam().J.asDiagonal();
  const double r = eq22_relative_residual(model_.M, d_.Z1, d_.k1, J, d_.P);
  EXPECT_LT(r, 1e-9);
  EXPECT_LT(d_.riccati_relative_residual, 1e-9);
  EXPECT_LE((d_.P - d_.P.transpose()).norm(), 1e-12 * d_.P.norm());
  EXPECT_GT(test::symmetric_eigenvalues(0.5 * (d_.P + d_.P.transpose())).minCoeff(), 0.0);
  // It is the CARE solution with A = M, G = k1 Z1 Z1^T, Q = J.
  const RiccatiSolution s = solve_care(model_.M, d_.k1 * d_.Z1 * d_.Z1.transpose(), J);
  EXPECT_LE((s.X - d_.P).norm(), 1e-9 * d_.P.norm());
}

TEST_P(Design, ClosedLoopIsHurwitz) {
  const StateMatrix Acl = model_.M - d_.k1 * d_.Z1 * d_.Z1.transpose() * d_.P;
  EXPECT_LE((d_.closed_loop - Acl).norm(), 1e-12 * Acl.norm());
  EXPECT_LT(test::spectral_abscissa(Acl), 0.0);
  // Eq. 22 gives a Lyapunov certificate: Acl^T P + P Acl = -J - k1 P Z1 Z1^T P < 0.
  const StateMatrix L = Acl.transpose() * d_.P + d_.P * Acl;
  EXPECT_LT(test::symmetric_eigenvalues(0.5 * (L + L.transpose())).maxCoeff(), 0.0);
}

TEST_P(Design, ReferenceStateSatisfiesEq24AndEq25) {
  AxisStateMatrix H = AxisStateMatrix::Zero();
  H(0, 0) = H(1, 1) = H(2, 2) = 1.0;  // [alpha, beta, p]
  EXPECT_EQ(d_.H, H);
  const StateMatrix K = d_.k1 * d_.Z1 * d_.Z1.transpose() * d_.P - model_.M;
  const AxisMatrix G0 = H * test::inverse(K) * d_.Z1;
  EXPECT_LE((d_.G0 - G0).norm(), 1e-10 * G0.norm());
  EXPECT_LE((d_.G0_inverse * d_.G0 - AxisMatrix::Identity()).norm(), 1e-10);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 0.1);
  for (int trial = 0; trial < 20; ++trial) {
    const AxisVector r(n(rng), n(rng), n(rng));
    const StateVector xr = d_.reference_state(r);
    EXPECT_LE((H * xr - r).norm(), 1e-12) << "eq. 24";
    EXPECT_LE((K * xr - d_.Z1 * d_.G0_inverse * r).norm(), 1e-10 * std::max(1.0, xr.norm())) << "eq. 25";
  }
  // The paper's own reference: alpha 5 deg, p 10 deg/s.
  const AxisVector r(5 * kRadPerDeg, 0.0, 10 * kRadPerDeg);
  EXPECT_LE((H * d_.reference_state(r) - r).norm(), 1e-13);
}

std::string design_case_name(const ::testing::TestParamInfo<DesignCase>& info) {
  static const char* const names[] = {"none_slope_1", "deadzone_slope_1_12", "backlash_slope_1_25", "weighted_k1_3"};
  return names[info.index];
}

INSTANTIATE_TEST_SUITE_P(
    Presets, Design,
    ::testing::Values(DesignCase{1.0, 1.5, SurfaceVector::Ones(), StateVector::Ones()},   // paper-none
                      DesignCase{1.12, 1.5, SurfaceVector::Ones(), StateVector::Ones()},  // dead zone (A5)
                      DesignCase{1.25, 1.5, SurfaceVector::Ones(), StateVector::Ones()},  // backlash (A5)
                      DesignCase{1.0, 3.0, (SurfaceVector() << 1, 2, 0.5, 1, 3).finished(),
                                 (StateVector() << 1, 2, 3, 0.5, 1).finished()}),
    design_case_name);

TEST(DesignModel, ReferenceModelIsTheSpecNumbers) {
  const AircraftModel m = ice101_reference_model();
  EXPECT_EQ(m.M, test::paper_M());
  EXPECT_EQ(m.Z_gamma, test::paper_Z_gamma());
  const auto lim = test::paper_limits();
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    EXPECT_NEAR(m.limits[i].position_min_rad, lim[i].position_min_rad, 1e-12) << kSurfaceNames[i];
    EXPECT_NEAR(m.limits[i].position_max_rad, lim[i].position_max_rad, 1e-12) << kSurfaceNames[i];
    EXPECT_NEAR(m.limits[i].rate_limit_rad_s, lim[i].rate_limit_rad_s, 1e-12) << kSurfaceNames[i];
  }
}

TEST(DesignRefuses, AResidualWorseThanAllowed) {
  DesignParameters p;
  p.max_riccati_relative_residual = -1.0;  // no residual can satisfy it
  EXPECT_THROW(design_controller(ice101_reference_model(), p), std::runtime_error);
}

TEST(DesignRefuses, AnUncontrollableModel) {
  // No surface has any effect: Z is zero, no stabilising P and no invertible G0.
  AircraftModel m = ice101_reference_model();
  m.Z_gamma.setZero();
  EXPECT_THROW(design_controller(m, DesignParameters{}), std::exception);
}

}  // namespace
}  // namespace fcs
