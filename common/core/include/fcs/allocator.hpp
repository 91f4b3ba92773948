// Control allocation (SPEC §5): find surface commands u with Z u = v.
#pragma once

#include "fcs/model.hpp"
#include "fcs/types.hpp"

#include <memory>
#include <string>

namespace fcs {

// The box a constrained allocator must respect this step: position limits intersected with what
// the rate limit allows from the previous command. Unconstrained allocators ignore it.
struct AllocationBounds {
  SurfaceVector lower = SurfaceVector::Constant(-1e300);
  SurfaceVector upper = SurfaceVector::Constant(1e300);
};

struct AllocationResult {
  SurfaceVector u = SurfaceVector::Zero();
  double allocation_error = 0.0;  // ||Z u - v|| of the command (rad/s^2)
  std::array<bool, kSurfaces> saturated{};  // u outside (or on) the bounds given
};

class Allocator {
 public:
  explicit Allocator(const EffectivenessMatrix& Z) : Z_(Z) {}
  virtual ~Allocator() = default;
  virtual AllocationResult allocate(const AxisVector& v, const AllocationBounds& bounds) = 0;
  virtual std::string name() const = 0;
  const EffectivenessMatrix& effectiveness() const { return Z_; }

 protected:
  // Fills allocation_error and saturated for u.
  AllocationResult finish(const SurfaceVector& u, const AxisVector& v, const AllocationBounds& bounds) const;
  EffectivenessMatrix Z_;
};

// Weighted pseudo-inverse, eq. 13-14: u = W Z^T (Z W Z^T)^-1 v, W = B^-2 (A6: B = I).
// Minimises ||B u|| subject to Z u = v.
class WeightedPseudoInverse final : public Allocator {
 public:
  WeightedPseudoInverse(const EffectivenessMatrix& Z, const SurfaceVector& B_diagonal);
  AllocationResult allocate(const AxisVector& v, const AllocationBounds& bounds) override;
  std::string name() const override { return "pseudo_inverse"; }
  // The m x n gain matrix W Z^T (Z W Z^T)^-1.
  const Eigen::Matrix<double, kSurfaces, kAxes>& gain() const { return gain_; }
  const SurfaceMatrix& weight() const { return W_; }

 private:
  SurfaceMatrix W_;
  Eigen::Matrix<double, kSurfaces, kAxes> gain_;
};

// The box for constrained allocators at a step: position limits intersected with the rate box
// around the previous commands.
AllocationBounds allocation_bounds(const std::array<SurfaceLimits, kSurfaces>& limits,
                                   const SurfaceVector& previous_command, double dt_s);

// An allocator plus the memory it needs between steps (its previous command, for the rate box).
// The allocator service and the in-process loop both allocate through this.
class AllocationStage {
 public:
  AllocationStage(std::unique_ptr<Allocator> allocator, const std::array<SurfaceLimits, kSurfaces>& limits);
  AllocationResult allocate(const AxisVector& v, double dt_s);
  Allocator& allocator() { return *allocator_; }
  const SurfaceVector& previous_command() const { return previous_; }

 private:
  std::unique_ptr<Allocator> allocator_;
  std::array<SurfaceLimits, kSurfaces> limits_;
  SurfaceVector previous_ = SurfaceVector::Zero();  // last command, clipped to the position box
};

}  // namespace fcs
