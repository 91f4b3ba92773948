#include "fcs/allocator.hpp"

#include <algorithm>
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

WeightedPseudoInverse::WeightedPseudoInverse(const EffectivenessMatrix& Z, const SurfaceVector& B_diagonal)
    : Allocator(Z) {
  if ((B_diagonal.array() <= 0.0).any()) {
    throw std::invalid_argument("pseudo_inverse: every weight in B must be positive");
  }
  // eq. 14 with W = B^-2 (A6)
  W_ = B_diagonal.array().square().inverse().matrix().asDiagonal();
  const AxisMatrix ZWZt = Z * W_ * Z.transpose();
  gain_ = W_ * Z.transpose() * ZWZt.inverse();
}

AllocationResult WeightedPseudoInverse::allocate(const AxisVector& v, const AllocationBounds& bounds) {
  return finish(gain_ * v, v, bounds);
}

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

AllocationStage::AllocationStage(std::unique_ptr<Allocator> allocator, const std::array<SurfaceLimits, kSurfaces>& limits)
    : allocator_(std::move(allocator)), limits_(limits) {}

AllocationResult AllocationStage::allocate(const AxisVector& v, double dt_s) {
  const AllocationBounds bounds = allocation_bounds(limits_, previous_, dt_s);
  AllocationResult r = allocator_->allocate(v, bounds);
  // The actuator will move at most to the box edge; the next box starts from there.
  previous_ = r.u.cwiseMax(bounds.lower).cwiseMin(bounds.upper);
  return r;
}

}  // namespace fcs
