// WLS allocation (SPEC §5): the active-set solution is the box-constrained optimum. Checked against
// an independent brute force that enumerates every active set (each surface free, at its lower or at
// its upper bound: 3^5 faces), solves the equality-constrained least squares on each face and keeps
// the cheapest feasible one. The cost is strictly convex (W_u > 0), so that optimum is unique.
#include "fcs/allocator.hpp"
#include "fcs/model.hpp"
#include "linalg.hpp"

#include <gtest/gtest.h>

#include <random>

namespace {

using fcs::kAxes;
using fcs::kSurfaces;

struct Problem {
  fcs::EffectivenessMatrix Z;
  fcs::WlsParameters p;
};

Eigen::Matrix<double, kAxes + kSurfaces, kSurfaces> stacked_A(const Problem& pr) {
  Eigen::Matrix<double, kAxes + kSurfaces, kSurfaces> A;
  A.topRows<kAxes>() = std::sqrt(pr.p.gamma) * pr.p.W_v_diagonal.asDiagonal() * pr.Z;
  A.bottomRows<kSurfaces>() = pr.p.W_u_diagonal.asDiagonal();
  return A;
}

Eigen::Matrix<double, kAxes + kSurfaces, 1> stacked_b(const Problem& pr, const fcs::AxisVector& v) {
  Eigen::Matrix<double, kAxes + kSurfaces, 1> b;
  b.head<kAxes>() = std::sqrt(pr.p.gamma) * pr.p.W_v_diagonal.cwiseProduct(v);
  b.tail<kSurfaces>() = pr.p.W_u_diagonal.cwiseProduct(pr.p.u_desired);
  return b;
}

double cost(const Problem& pr, const fcs::AxisVector& v, const fcs::SurfaceVector& u) {
  return (stacked_A(pr) * u - stacked_b(pr, v)).squaredNorm();
}

fcs::SurfaceVector brute_force(const Problem& pr, const fcs::AxisVector& v, const fcs::AllocationBounds& bx) {
  const auto A = stacked_A(pr);
  const auto b = stacked_b(pr, v);
  double best = std::numeric_limits<double>::infinity();
  fcs::SurfaceVector best_u = fcs::SurfaceVector::Zero();
  int combos = 1;
  for (int i = 0; i < kSurfaces; ++i) combos *= 3;
  for (int c = 0; c < combos; ++c) {
    fcs::SurfaceVector u = fcs::SurfaceVector::Zero();
    std::vector<int> free;
    int code = c;
    for (int i = 0; i < kSurfaces; ++i, code /= 3) {
      const int s = code % 3;
      if (s == 0) free.push_back(i);
      if (s == 1) u[i] = bx.lower[i];
      if (s == 2) u[i] = bx.upper[i];
    }
    if (!free.empty()) {
      Eigen::MatrixXd Af(A.rows(), static_cast<Eigen::Index>(free.size()));
      for (std::size_t k = 0; k < free.size(); ++k) Af.col(static_cast<Eigen::Index>(k)) = A.col(free[k]);
      const Eigen::VectorXd rhs = b - A * u;
      const Eigen::VectorXd uf = Af.householderQr().solve(rhs);
      bool feasible = true;
      for (std::size_t k = 0; k < free.size(); ++k) {
        const int i = free[k];
        u[i] = uf[static_cast<Eigen::Index>(k)];
        if (u[i] < bx.lower[i] - 1e-12 || u[i] > bx.upper[i] + 1e-12) feasible = false;
      }
      if (!feasible) continue;
    }
    const double f = (A * u - b).squaredNorm();
    if (f < best) {
      best = f;
      best_u = u;
    }
  }
  return best_u;
}

TEST(Wls, MatchesBruteForceOnRandomBoundedProblems) {
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const fcs::AircraftModel m = fcs::ice101_reference_model();
  Problem pr{m.effectiveness(), {}};
  int active_seen = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    // Random weights around 1, random box around 0 of random width, random v of a size that
    // sometimes fits and sometimes saturates.
    for (int i = 0; i < kSurfaces; ++i) pr.p.W_u_diagonal[i] = 0.5 + std::abs(uni(rng));
    for (int i = 0; i < kAxes; ++i) pr.p.W_v_diagonal[i] = 0.5 + std::abs(uni(rng));
    fcs::AllocationBounds bx;
    for (int i = 0; i < kSurfaces; ++i) {
      const double c = 0.2 * uni(rng);
      const double w = 0.01 + 0.5 * std::abs(uni(rng));
      bx.lower[i] = c - w;
      bx.upper[i] = c + w;
    }
    const double scale = trial % 3 == 0 ? 0.2 : 3.0;
    const fcs::AxisVector v = scale * fcs::AxisVector(uni(rng), uni(rng), uni(rng));
    fcs::WlsAllocator wls(pr.Z, pr.p);
    const fcs::AllocationResult r = wls.allocate(v, bx);
    const fcs::SurfaceVector ref = brute_force(pr, v, bx);
    ASSERT_LE((r.u - ref).cwiseAbs().maxCoeff(), 1e-9)
        << "trial " << trial << "\nwls " << r.u.transpose() << "\nref " << ref.transpose();
    EXPECT_LE(cost(pr, v, r.u), cost(pr, v, ref) * (1 + 1e-12) + 1e-15);
    for (int i = 0; i < kSurfaces; ++i) {
      ASSERT_GE(r.u[i], bx.lower[i]);
      ASSERT_LE(r.u[i], bx.upper[i]);
      if (r.u[i] == bx.lower[i] || r.u[i] == bx.upper[i]) ++active_seen;
    }
  }
  EXPECT_GT(active_seen, 1000) << "the sweep must exercise active bounds, not only interior solutions";
}

TEST(Wls, WarmStartedSequenceStaysOptimal) {
  // The allocator keeps its solution and working set between calls; a sequence of slowly moving
  // problems (as in flight) must give the optimum every time.
  const fcs::AircraftModel m = fcs::ice101_reference_model();
  Problem pr{m.effectiveness(), {}};
  fcs::WlsAllocator wls(pr.Z, pr.p);
  fcs::SurfaceVector prev = fcs::SurfaceVector::Zero();
  for (int k = 0; k < 2000; ++k) {
    const double t = k * 0.01;
    const fcs::AxisVector v(4.0 * std::sin(t), 2.0 * std::cos(0.7 * t), 1.5 * std::sin(1.3 * t));
    const fcs::AllocationBounds bx = fcs::allocation_bounds(m.limits, prev, 0.01);
    const fcs::AllocationResult r = wls.allocate(v, bx);
    ASSERT_LE((r.u - brute_force(pr, v, bx)).cwiseAbs().maxCoeff(), 1e-9) << "step " << k;
    prev = r.u;
  }
}

TEST(Wls, EqualsPseudoInverseWhenNoBoundIsActive) {
  // With u_d = 0, W_u = I and gamma -> large, the unconstrained WLS optimum tends to the minimum-norm
  // solution of Z u = v, i.e. the pseudo-inverse (eq. 14, B = I). gamma = 1e6 leaves a relative
  // difference of order 1/gamma.
  const fcs::AircraftModel m = fcs::ice101_reference_model();
  fcs::WlsAllocator wls(m.effectiveness(), fcs::WlsParameters{});
  fcs::WeightedPseudoInverse pinv(m.effectiveness(), fcs::SurfaceVector::Ones());
  const fcs::AllocationBounds wide;  // no bound
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    const fcs::AxisVector v(uni(rng), uni(rng), uni(rng));
    const fcs::SurfaceVector a = wls.allocate(v, wide).u;
    const fcs::SurfaceVector b = pinv.allocate(v, wide).u;
    ASSERT_LE((a - b).norm(), 1e-5 * (1.0 + b.norm())) << "trial " << trial;
  }
}

TEST(RedistributedPseudoInverse, StaysInBoxAndEqualsPseudoInverseInside) {
  const fcs::AircraftModel m = fcs::ice101_reference_model();
  fcs::RedistributedPseudoInverse rpi(m.effectiveness(), fcs::SurfaceVector::Ones());
  fcs::WeightedPseudoInverse pinv(m.effectiveness(), fcs::SurfaceVector::Ones());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  fcs::AllocationBounds bx;
  for (int i = 0; i < kSurfaces; ++i) {
    bx.lower[i] = m.limits[static_cast<std::size_t>(i)].position_min_rad;
    bx.upper[i] = m.limits[static_cast<std::size_t>(i)].position_max_rad;
  }
  int redistributed = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const fcs::AxisVector v = 2.0 * fcs::AxisVector(uni(rng), uni(rng), uni(rng));
    const fcs::AllocationResult r = rpi.allocate(v, bx);
    const fcs::AllocationResult p = pinv.allocate(v, bx);
    for (int i = 0; i < kSurfaces; ++i) {
      ASSERT_GE(r.u[i], bx.lower[i]);
      ASSERT_LE(r.u[i], bx.upper[i]);
    }
    const bool pinv_inside = ((p.u - bx.lower).array() >= 0).all() && ((bx.upper - p.u).array() >= 0).all();
    if (pinv_inside) {
      ASSERT_LE((r.u - p.u).norm(), 1e-12);
    } else {
      ++redistributed;
      // Redistribution leaves an error only once the surfaces still inside their box can no longer
      // span the three axes: otherwise it solves Z u = v exactly with them.
      if (r.allocation_error > 1e-9) {
        Eigen::Matrix<double, kAxes, Eigen::Dynamic> Zfree(kAxes, 0);
        for (int i = 0; i < kSurfaces; ++i) {
          if (r.u[i] > bx.lower[i] && r.u[i] < bx.upper[i]) {
            Zfree.conservativeResize(Eigen::NoChange, Zfree.cols() + 1);
            Zfree.col(Zfree.cols() - 1) = m.effectiveness().col(i);
          }
        }
        const auto rank = Zfree.cols() == 0 ? 0 : fcs::test::rank(Zfree);
        EXPECT_LT(rank, kAxes) << "trial " << trial << ": error " << r.allocation_error
                               << " with free surfaces spanning";
      }
    }
  }
  EXPECT_GT(redistributed, 100);
}

}  // namespace
