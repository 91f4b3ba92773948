#include "fcs/allocator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace fcs {

AllocationResult Allocator::finish(const SurfaceVector& u, const AxisVector& v, const AllocationBounds& bounds) const {
  AllocationResult r;
  r.u = u;
  r.allocation_error = (Z_ * u - v).norm();
  for (int i = 0; i < kSurfaces; ++i) {
    r.saturated[static_cast<std::size_t>(i)] = u[i] <= bounds.lower[i] || u[i] >= bounds.upper[i];
  }
  return r;
}

namespace {
void check_weights(const SurfaceVector& B, const char* who) {
  if (!((B.array() > 0.0).all() && B.allFinite())) {
    throw std::invalid_argument(std::string(who) + ": every weight in B must be a positive number");
  }
}

// u = W^1/2 (Z_f W^1/2)^+ v with W^1/2 = B^-1: the weighted minimum-norm least-squares solution,
// which equals eq. 14's W Z^T (Z W Z^T)^-1 v whenever Z_f has full row rank.
Eigen::Matrix<double, kSurfaces, kAxes> weighted_gain(const EffectivenessMatrix& Z, const SurfaceVector& B,
                                                      const std::array<bool, kSurfaces>& free) {
  SurfaceVector w_half = B.cwiseInverse();
  for (int i = 0; i < kSurfaces; ++i)
    if (!free[static_cast<std::size_t>(i)]) w_half[i] = 0.0;
  const EffectivenessMatrix Zw = Z * w_half.asDiagonal();
  const AxisMatrix ZWZt = Zw * Zw.transpose();
  Eigen::LDLT<AxisMatrix> ldlt(ZWZt);
  // Full row rank (the usual case): eq. 14 directly. Otherwise the pseudo-inverse of Z W^1/2.
  if (ldlt.info() == Eigen::Success && ldlt.isPositive() && ldlt.vectorD().minCoeff() > 1e-12 * ZWZt.trace()) {
    return w_half.asDiagonal() * Zw.transpose() * ldlt.solve(AxisMatrix::Identity());
  }
  const Eigen::CompleteOrthogonalDecomposition<EffectivenessMatrix> cod(Zw);
  return w_half.asDiagonal() * cod.pseudoInverse();
}
}  // namespace

SurfaceVector weighted_min_norm(const EffectivenessMatrix& Z, const SurfaceVector& B_diagonal,
                                const std::array<bool, kSurfaces>& free, const AxisVector& v) {
  return weighted_gain(Z, B_diagonal, free) * v;
}

// ---------------------------------------------------------------------------------------------
WeightedPseudoInverse::WeightedPseudoInverse(const EffectivenessMatrix& Z, const SurfaceVector& B_diagonal)
    : Allocator(Z) {
  check_weights(B_diagonal, "pseudo_inverse");
  W_ = B_diagonal.array().square().inverse().matrix().asDiagonal();  // eq. 14, W = B^-2 (A6)
  set_effectiveness(Z);
}

void WeightedPseudoInverse::set_effectiveness(const EffectivenessMatrix& Z) {
  Z_ = Z;
  std::array<bool, kSurfaces> all{};
  all.fill(true);
  gain_ = weighted_gain(Z, W_.diagonal().cwiseSqrt().cwiseInverse(), all);
}

AllocationResult WeightedPseudoInverse::allocate(const AxisVector& v, const AllocationBounds& bounds) {
  return finish(gain_ * v, v, bounds);
}

// ---------------------------------------------------------------------------------------------
RedistributedPseudoInverse::RedistributedPseudoInverse(const EffectivenessMatrix& Z, const SurfaceVector& B_diagonal)
    : Allocator(Z), B_(B_diagonal) {
  check_weights(B_diagonal, "redistributed_pseudo_inverse");
}

AllocationResult RedistributedPseudoInverse::allocate(const AxisVector& v, const AllocationBounds& bounds) {
  std::array<bool, kSurfaces> free{};
  free.fill(true);
  SurfaceVector u_fixed = SurfaceVector::Zero();
  SurfaceVector u = SurfaceVector::Zero();
  for (int pass = 0; pass < kSurfaces; ++pass) {
    const AxisVector remainder = v - Z_ * u_fixed;
    u = u_fixed + weighted_min_norm(Z_, B_, free, remainder);
    bool clipped_any = false;
    for (int i = 0; i < kSurfaces; ++i) {
      const auto si = static_cast<std::size_t>(i);
      if (!free[si]) continue;
      if (u[i] < bounds.lower[i] || u[i] > bounds.upper[i]) {
        u_fixed[i] = std::clamp(u[i], bounds.lower[i], bounds.upper[i]);
        free[si] = false;
        clipped_any = true;
      }
    }
    if (!clipped_any) break;
    // Every surface fixed: nothing left to redistribute to.
    if (std::none_of(free.begin(), free.end(), [](bool f) { return f; })) {
      u = u_fixed;
      break;
    }
  }
  // A last pass may still leave a surface outside its box when no pass was left: clip it.
  u = u.cwiseMax(bounds.lower).cwiseMin(bounds.upper);
  return finish(u, v, bounds);
}

// ---------------------------------------------------------------------------------------------
WlsAllocator::WlsAllocator(const EffectivenessMatrix& Z, const WlsParameters& params) : Allocator(Z), p_(params) {
  if (!((p_.W_u_diagonal.array() > 0.0).all() && (p_.W_v_diagonal.array() > 0.0).all() && p_.gamma > 0.0)) {
    throw std::invalid_argument("wls: weights W_u, W_v and gamma must be positive");
  }
  if (p_.max_iterations < 1) throw std::invalid_argument("wls: max_iterations must be at least 1");
}

AllocationResult WlsAllocator::allocate(const AxisVector& v, const AllocationBounds& bounds) {
  constexpr int kRows = kAxes + kSurfaces;
  using RowsVector = Eigen::Matrix<double, kRows, 1>;
  using FreeMatrix = Eigen::Matrix<double, kRows, Eigen::Dynamic, 0, kRows, kSurfaces>;
  using FreeVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kSurfaces, 1>;

  // Least-squares form: min ||A u - b||, A = [sqrt(gamma) W_v Z; W_u], b = [sqrt(gamma) W_v v; W_u u_d].
  const double sg = std::sqrt(p_.gamma);
  Eigen::Matrix<double, kRows, kSurfaces> A;
  A.topRows<kAxes>() = sg * p_.W_v_diagonal.asDiagonal() * Z_;
  A.bottomRows<kSurfaces>() = p_.W_u_diagonal.asDiagonal();
  RowsVector b;
  b.head<kAxes>() = sg * p_.W_v_diagonal.cwiseProduct(v);
  b.tail<kSurfaces>() = p_.W_u_diagonal.cwiseProduct(p_.u_desired);

  // Warm start: the previous solution, moved into this step's box; keep its working set where the
  // point still sits on that bound.
  SurfaceVector u = u_.cwiseMax(bounds.lower).cwiseMin(bounds.upper);
  std::array<int, kSurfaces> W = working_;
  for (int i = 0; i < kSurfaces; ++i) {
    auto& w = W[static_cast<std::size_t>(i)];
    if (bounds.lower[i] >= bounds.upper[i]) {
      w = -1;  // a box of zero width (a fixed surface): always on its bound
      u[i] = bounds.lower[i];
    } else if (u[i] <= bounds.lower[i]) {
      w = w == 0 ? 0 : -1;
    } else if (u[i] >= bounds.upper[i]) {
      w = w == 0 ? 0 : 1;
    } else {
      w = 0;
    }
  }
  RowsVector d = b - A * u;

  iterations_ = 0;
  for (int iter = 0; iter < p_.max_iterations; ++iter) {
    ++iterations_;
    int idx[kSurfaces];
    int nf = 0;
    for (int i = 0; i < kSurfaces; ++i)
      if (W[static_cast<std::size_t>(i)] == 0) idx[nf++] = i;

    SurfaceVector p = SurfaceVector::Zero();
    FreeMatrix Af(kRows, nf);
    if (nf > 0) {
      for (int k = 0; k < nf; ++k) Af.col(k) = A.col(idx[k]);
      // Af has full column rank (the W_u block), so this least-squares solve is unique.
      const FreeVector pf = Af.colPivHouseholderQr().solve(d);
      for (int k = 0; k < nf; ++k) p[idx[k]] = pf[k];
    }
    const SurfaceVector u_opt = u + p;
    bool feasible = true;
    for (int k = 0; k < nf; ++k) {
      const int i = idx[k];
      if (u_opt[i] < bounds.lower[i] || u_opt[i] > bounds.upper[i]) feasible = false;
    }
    if (feasible) {
      u = u_opt;
      d = b - A * u;
      // Lagrange multipliers of the active bounds: lambda_i = W_i (A^T d)_i >= 0 at the optimum.
      const SurfaceVector g = A.transpose() * d;
      int i_neg = -1;
      double lambda_min = 0.0;
      for (int i = 0; i < kSurfaces; ++i) {
        const int w = W[static_cast<std::size_t>(i)];
        if (w == 0 || bounds.lower[i] >= bounds.upper[i]) continue;
        const double lambda = w * g[i];
        if (lambda < lambda_min - 1e-12 * (1.0 + std::abs(g[i]))) {
          lambda_min = lambda;
          i_neg = i;
        }
      }
      if (i_neg < 0) break;                    // optimal
      W[static_cast<std::size_t>(i_neg)] = 0;  // free the bound that holds the cost up
    } else {
      // Step towards u_opt until the first free surface reaches its bound; that bound joins the set.
      double alpha = 1.0;
      int i_alpha = -1;
      for (int k = 0; k < nf; ++k) {
        const int i = idx[k];
        double dist = 1.0;
        if (p[i] < 0.0)
          dist = (bounds.lower[i] - u[i]) / p[i];
        else if (p[i] > 0.0)
          dist = (bounds.upper[i] - u[i]) / p[i];
        if (dist < alpha) {
          alpha = dist;
          i_alpha = i;
        }
      }
      u += alpha * p;
      if (i_alpha >= 0) {
        const bool upper = p[i_alpha] > 0.0;
        u[i_alpha] = upper ? bounds.upper[i_alpha] : bounds.lower[i_alpha];
        W[static_cast<std::size_t>(i_alpha)] = upper ? 1 : -1;
      }
      d = b - A * u;
    }
  }
  u = u.cwiseMax(bounds.lower).cwiseMin(bounds.upper);
  u_ = u;
  working_ = W;
  return finish(u, v, bounds);
}

// ---------------------------------------------------------------------------------------------
AllocationBounds allocation_bounds(const std::array<SurfaceLimits, kSurfaces>& limits,
                                   const SurfaceVector& previous_command, double dt_s) {
  AllocationBounds b;
  for (int i = 0; i < kSurfaces; ++i) {
    const SurfaceLimits& l = limits[static_cast<std::size_t>(i)];
    const double step = l.rate_limit_rad_s * dt_s;
    b.lower[i] = std::max(l.position_min_rad, previous_command[i] - step);
    b.upper[i] = std::min(l.position_max_rad, previous_command[i] + step);
  }
  return b;
}

AllocationStage::AllocationStage(std::unique_ptr<Allocator> allocator,
                                 const std::array<SurfaceLimits, kSurfaces>& limits, bool reconfiguration)
    : allocator_(std::move(allocator)),
      nominal_Z_(allocator_->effectiveness()),
      limits_(limits),
      reconfiguration_(reconfiguration) {}

void AllocationStage::set_health(int surface, const SurfaceAllocationHealth& h) {
  if (!reconfiguration_) return;
  auto& cur = health_[static_cast<std::size_t>(surface)];
  const bool changed = cur.effectiveness != h.effectiveness || cur.position_fixed != h.position_fixed;
  cur = h;
  any_fixed_ = std::any_of(health_.begin(), health_.end(), [](const auto& x) { return x.position_fixed; });
  if (!changed) return;
  apply_health();
}

// Scale each column by its effectiveness; a fixed surface's column leaves the problem.
void AllocationStage::apply_health() {
  EffectivenessMatrix Z = nominal_Z_;
  for (int i = 0; i < kSurfaces; ++i) {
    const auto& hi = health_[static_cast<std::size_t>(i)];
    Z.col(i) *= hi.position_fixed ? 0.0 : hi.effectiveness;
  }
  allocator_->set_effectiveness(Z);
}

void AllocationStage::replace_allocator(std::unique_ptr<Allocator> allocator) {
  allocator_ = std::move(allocator);
  apply_health();
}

void AllocationStage::restart_from(const SurfaceVector& command_rad) {
  for (int i = 0; i < kSurfaces; ++i) {
    const SurfaceLimits& l = limits_[static_cast<std::size_t>(i)];
    previous_[i] = std::clamp(command_rad[i], l.position_min_rad, l.position_max_rad);
  }
}

AllocationResult AllocationStage::allocate(const AxisVector& v, double dt_s) {
  AllocationBounds bounds = allocation_bounds(limits_, previous_, dt_s);
  AllocationResult r;
  if (!any_fixed_) {
    r = allocator_->allocate(v, bounds);
  } else {
    // A stuck or hard-over surface contributes Z_i p_i whatever we command: move it to the right-hand side.
    AxisVector rhs = v;
    for (int i = 0; i < kSurfaces; ++i) {
      const auto& h = health_[static_cast<std::size_t>(i)];
      if (!h.position_fixed) continue;
      rhs -= nominal_Z_.col(i) * h.fixed_position_rad;
      const double p = std::clamp(h.fixed_position_rad, limits_[static_cast<std::size_t>(i)].position_min_rad,
                                  limits_[static_cast<std::size_t>(i)].position_max_rad);
      bounds.lower[i] = bounds.upper[i] = p;
    }
    r = allocator_->allocate(rhs, bounds);
    for (int i = 0; i < kSurfaces; ++i) {
      const auto& h = health_[static_cast<std::size_t>(i)];
      if (h.position_fixed) r.u[i] = h.fixed_position_rad;
    }
  }
  if (reconfiguration_) {
    // The error the allocator expects to leave, with the surfaces as they are known to be.
    EffectivenessMatrix Z = nominal_Z_;
    for (int i = 0; i < kSurfaces; ++i) {
      const auto& h = health_[static_cast<std::size_t>(i)];
      if (!h.position_fixed) Z.col(i) *= h.effectiveness;
    }
    r.allocation_error = (Z * r.u - v).norm();
  }
  // The actuator will move at most to the box edge; the next box starts from there.
  previous_ = r.u.cwiseMax(bounds.lower).cwiseMin(bounds.upper);
  return r;
}

}  // namespace fcs
