// Allocation (SPEC §5, eq. 13-14): the weighted pseudo-inverse gives Z u = v with minimum ||B u||.
#include "fcs/actuator.hpp"
#include "fcs/allocator.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <type_traits>
#include <utility>

namespace fcs {
namespace {

EffectivenessMatrix paper_Z() { return test::paper_Z_gamma().bottomRows<3>(); }  // A2: rows p, q, r

// Orthonormal basis of the null space of Z (m - n = 2 columns), from an SVD.
Eigen::Matrix<double, kSurfaces, kSurfaces - kAxes> null_space(const EffectivenessMatrix& Z) {
  return test::null_space(Z);
}

// Independent solution of  min ||B u||^2  s.t.  Z u = v  by its KKT system
//   [ 2 B^2  Z^T ] [u]   [0]
//   [ Z      0   ] [l] = [v]
SurfaceVector kkt_solution(const EffectivenessMatrix& Z, const SurfaceVector& B, const AxisVector& v) {
  Eigen::Matrix<double, 8, 8> K = Eigen::Matrix<double, 8, 8>::Zero();
  K.topLeftCorner<5, 5>() = 2.0 * B.array().square().matrix().asDiagonal();
  K.topRightCorner<5, 3>() = Z.transpose();
  K.bottomLeftCorner<3, 5>() = Z;
  Eigen::Matrix<double, 8, 1> rhs = Eigen::Matrix<double, 8, 1>::Zero();
  rhs.tail<3>() = v;
  const Eigen::Matrix<double, 8, 1> sol = test::solve(K, rhs);
  return sol.head<5>();
}

class PseudoInverse : public ::testing::TestWithParam<int> {
 protected:
  SurfaceVector B() const {
    switch (GetParam()) {
      case 0:
        return SurfaceVector::Ones();  // A6
      case 1:
        return (SurfaceVector() << 1.0, 2.0, 0.5, 3.0, 1.0).finished();
      default:
        return (SurfaceVector() << 0.2, 0.2, 5.0, 1.0, 4.0).finished();
    }
  }
  // The same helper shape as PX4's allocator tests: allocate(roll, pitch, yaw).
  AllocationResult allocate(double roll, double pitch, double yaw) {
    WeightedPseudoInverse a(paper_Z(), B());
    return a.allocate(AxisVector(roll, pitch, yaw), AllocationBounds{});
  }
};

TEST_P(PseudoInverse, GainAndWeightAreEq14) {
  const EffectivenessMatrix Z = paper_Z();
  WeightedPseudoInverse a(Z, B());
  const SurfaceMatrix W = B().array().inverse().square().matrix().asDiagonal();  // W = B^-2
  EXPECT_LE((a.weight() - W).norm(), 1e-14 * W.norm());
  const Eigen::Matrix<double, 5, 3> expected = W * Z.transpose() * (Z * W * Z.transpose()).inverse();
  EXPECT_LE((a.gain() - expected).norm(), 1e-12 * expected.norm());
  EXPECT_LE((Z * a.gain() - AxisMatrix::Identity()).norm(), 1e-12);
  EXPECT_EQ(a.name(), "pseudo_inverse");
  EXPECT_EQ(a.effectiveness(), Z);
}

TEST_P(PseudoInverse, SatisfiesZuEqualsV) {
  const EffectivenessMatrix Z = paper_Z();
  WeightedPseudoInverse a(Z, B());
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const AxisVector v(n(rng), n(rng), n(rng));
    const AllocationResult res = a.allocate(v, AllocationBounds{});
    EXPECT_LE((Z * res.u - v).norm(), 1e-12 * std::max(1.0, v.norm())) << "trial " << trial;
    EXPECT_LE(res.allocation_error, 1e-12 * std::max(1.0, v.norm()));
    EXPECT_NEAR(res.allocation_error, (Z * res.u - v).norm(), 1e-14);
  }
  // Helper-style table rows: pure roll, pitch, yaw each achieved.
  for (const AxisVector& v : {AxisVector(1, 0, 0), AxisVector(0, 1, 0), AxisVector(0, 0, 1)}) {
    EXPECT_LE((Z * allocate(v[0], v[1], v[2]).u - v).norm(), 1e-12);
  }
  EXPECT_EQ(allocate(0, 0, 0).u, SurfaceVector::Zero());
}

TEST_P(PseudoInverse, IsTheWeightedMinimumNormSolution) {
  const EffectivenessMatrix Z = paper_Z();
  const SurfaceVector b = B();
  WeightedPseudoInverse a(Z, b);
  const auto N = null_space(Z);
  ASSERT_LE((Z * N).norm(), 1e-12);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const AxisVector v(n(rng), n(rng), n(rng));
    const SurfaceVector u = a.allocate(v, AllocationBounds{}).u;
    const double cost = (b.asDiagonal() * u).norm();
    // Every other feasible u' = u + N c costs at least as much.
    for (int k = 0; k < 50; ++k) {
      const double scale = std::pow(10.0, -6 + k % 8);
      const Eigen::Vector2d c(scale * n(rng), scale * n(rng));
      const SurfaceVector other = u + N * c;
      ASSERT_LE((Z * other - v).norm(), 1e-10 * std::max(1.0, v.norm()));  // still feasible
      ASSERT_LE(cost, (b.asDiagonal() * other).norm() * (1 + 1e-13)) << "trial " << trial << " k " << k;
    }
    // And it equals the closed-form KKT solution.
    const SurfaceVector ref = kkt_solution(Z, b, v);
    EXPECT_LE((u - ref).norm(), 1e-10 * std::max(1.0, ref.norm())) << "trial " << trial;
    // Optimality: B^2 u is orthogonal to the null space of Z.
    EXPECT_LE((N.transpose() * (b.array().square().matrix().asDiagonal() * u)).norm(), 1e-10 * std::max(1.0, u.norm()));
  }
}

INSTANTIATE_TEST_SUITE_P(Weights, PseudoInverse, ::testing::Values(0, 1, 2));

TEST(PseudoInverse, ExpensiveSurfaceIsUsedLess) {
  // Raising B_i (a more expensive surface) must not increase |u_i| for the same v.
  const EffectivenessMatrix Z = paper_Z();
  const AxisVector v(0.3, -0.2, 0.1);
  SurfaceVector b = SurfaceVector::Ones();
  const SurfaceVector u1 = WeightedPseudoInverse(Z, b).allocate(v, AllocationBounds{}).u;
  b[3] = 10.0;
  const SurfaceVector u2 = WeightedPseudoInverse(Z, b).allocate(v, AllocationBounds{}).u;
  EXPECT_LT(std::abs(u2[3]), std::abs(u1[3]));
}

TEST(PseudoInverse, SaturationFlagsFollowTheBoundsGiven) {
  WeightedPseudoInverse a(paper_Z(), SurfaceVector::Ones());
  const AxisVector v(2.0, -1.0, 0.5);
  const SurfaceVector u = a.allocate(v, AllocationBounds{}).u;
  AllocationBounds tight;
  tight.lower = SurfaceVector::Constant(-1e300);
  tight.upper = SurfaceVector::Constant(1e300);
  // Put surface 0's box strictly below its command and surface 2's strictly above it.
  tight.upper[0] = u[0] - 0.1;
  tight.lower[0] = u[0] - 0.2;
  tight.lower[2] = u[2] + 0.1;
  tight.upper[2] = u[2] + 0.2;
  const AllocationResult res = a.allocate(v, tight);
  EXPECT_TRUE(res.saturated[0]);
  EXPECT_FALSE(res.saturated[1]);
  EXPECT_TRUE(res.saturated[2]);
  EXPECT_FALSE(res.saturated[3]);
  EXPECT_FALSE(res.saturated[4]);
  // The unconstrained pseudo-inverse ignores the box.
  EXPECT_LE((res.u - u).norm(), 1e-15);
  const AllocationResult free_res = a.allocate(v, AllocationBounds{});
  for (bool s : free_res.saturated) EXPECT_FALSE(s);
}

TEST(AllocationBounds, PositionBoxIntersectedWithRateBox) {
  const auto lim = test::paper_limits();
  const double dt = 0.01;
  SurfaceVector prev;
  prev << 0.0, 29.0 * kRadPerDeg, -30.0 * kRadPerDeg, 0.0, 59.5 * kRadPerDeg;
  const AllocationBounds b = allocation_bounds(lim, prev, dt);
  for (int i = 0; i < kSurfaces; ++i) {
    const auto& L = lim[static_cast<std::size_t>(i)];
    const double lo = std::max(L.position_min_rad, prev[i] - L.rate_limit_rad_s * dt);
    const double hi = std::min(L.position_max_rad, prev[i] + L.rate_limit_rad_s * dt);
    EXPECT_NEAR(b.lower[i], lo, 1e-15) << kSurfaceNames[static_cast<std::size_t>(i)];
    EXPECT_NEAR(b.upper[i], hi, 1e-15) << kSurfaceNames[static_cast<std::size_t>(i)];
    EXPECT_LE(b.lower[i], b.upper[i]);
  }
  // Spot values from the numbers: left elevon at 0 -> +-1.5 deg; right elevon at 29 deg -> [27.5, 30];
  // pitch flap at -30 -> [-30, -29.5]; left AMT at 0 -> [0, 1.5]; right AMT at 59.5 -> [58, 60].
  EXPECT_NEAR(b.lower[0] * kDegPerRad, -1.5, 1e-12);
  EXPECT_NEAR(b.upper[1] * kDegPerRad, 30.0, 1e-12);
  EXPECT_NEAR(b.lower[1] * kDegPerRad, 27.5, 1e-12);
  EXPECT_NEAR(b.lower[2] * kDegPerRad, -30.0, 1e-12);
  EXPECT_NEAR(b.upper[2] * kDegPerRad, -29.5, 1e-12);
  EXPECT_NEAR(b.lower[3] * kDegPerRad, 0.0, 1e-12);
  EXPECT_NEAR(b.upper[4] * kDegPerRad, 60.0, 1e-12);
  EXPECT_NEAR(b.lower[4] * kDegPerRad, 58.0, 1e-12);
}

// AllocationStage gains a reconfiguration switch in a later issue; build it either way, switched off.
// (A template, so that only the branch that fits is compiled.)
template <typename Stage = AllocationStage>
Stage make_stage(std::unique_ptr<Allocator> a, const std::array<SurfaceLimits, kSurfaces>& lim) {
  if constexpr (std::is_constructible_v<Stage, std::unique_ptr<Allocator>, const std::array<SurfaceLimits, kSurfaces>&,
                                        bool>) {
    return Stage(std::move(a), lim, false);
  } else {
    return Stage(std::move(a), lim);
  }
}

TEST(AllocationStage, BoxFollowsWhereTheActuatorCommandWillBe) {
  // The stage's memory is the start of next step's rate box. The actuator rate-limits and clips every
  // command (SPEC §4 steps 2-3), so the surface's command ends up at u clipped to this step's box;
  // the stage must remember exactly that, or its rate box drifts away from the real surface.
  const auto lim = test::paper_limits();
  const EffectivenessMatrix Z = paper_Z();
  AllocationStage stage = make_stage(std::make_unique<WeightedPseudoInverse>(Z, SurfaceVector::Ones()), lim);
  EXPECT_EQ(stage.previous_command(), SurfaceVector::Zero());
  EXPECT_EQ(stage.allocator().name(), "pseudo_inverse");
  ActuatorPreset none;
  none.kind = NonlinearityKind::kNone;
  ActuatorBank bank(lim, none);
  const double dt = 1e-3;
  std::mt19937_64 rng(8);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    // Small commands, then huge ones that push every surface onto its rate and position limits.
    const double scale = k < 500 ? 0.001 : (k < 1000 ? 50.0 : 0.2);
    const AxisVector v(scale * n(rng), scale * n(rng), scale * n(rng));
    const SurfaceVector prev = stage.previous_command();
    const AllocationBounds box = allocation_bounds(lim, prev, dt);
    const AllocationResult r = stage.allocate(v, dt);
    EXPECT_LE((Z * r.u - v).norm(), 1e-12 * std::max(1.0, v.norm()));  // unconstrained: exact
    std::array<ActuatorStepReport, kSurfaces> rep{};
    bank.step(r.u, k * dt, dt, &rep);
    for (int i = 0; i < kSurfaces; ++i) {
      const auto& L = lim[static_cast<std::size_t>(i)];
      const double expected = std::clamp(r.u[i], box.lower[i], box.upper[i]);
      ASSERT_NEAR(stage.previous_command()[i], expected, 1e-15) << "k = " << k << " surface " << i;
      ASSERT_GE(stage.previous_command()[i], L.position_min_rad);
      ASSERT_LE(stage.previous_command()[i], L.position_max_rad);
      ASSERT_NEAR(stage.previous_command()[i], rep[static_cast<std::size_t>(i)].command_rad, 1e-12)
          << "stage and actuator disagree on where surface " << i << " is, k = " << k;
    }
  }
}

}  // namespace
}  // namespace fcs

namespace fcs {
namespace {

TEST(AllocationStage, RestartFromMovesTheRateBox) {
  // An allocator joining a running loop restarts its rate box from the surfaces (docs/RESILIENCE.md).
  const auto lim = test::paper_limits();
  AllocationStage stage = make_stage(std::make_unique<WeightedPseudoInverse>(paper_Z(), SurfaceVector::Ones()), lim);
  SurfaceVector u;
  u << 0.1, -0.2, 0.05, 0.3, 2.0;  // the last beyond its 60 deg limit: clipped
  stage.restart_from(u);
  for (int i = 0; i < kSurfaces; ++i) {
    const auto& L = lim[static_cast<std::size_t>(i)];
    EXPECT_DOUBLE_EQ(stage.previous_command()[i], std::clamp(u[i], L.position_min_rad, L.position_max_rad));
  }
  const AllocationBounds box = allocation_bounds(lim, stage.previous_command(), 1e-3);
  EXPECT_NEAR(box.lower[0], 0.1 - lim[0].rate_limit_rad_s * 1e-3, 1e-15);
  EXPECT_NEAR(box.upper[1], -0.2 + lim[1].rate_limit_rad_s * 1e-3, 1e-15);
}

}  // namespace
}  // namespace fcs
