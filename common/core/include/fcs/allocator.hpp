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
  double allocation_error = 0.0;            // ||Z u - v|| of the command (rad/s^2)
  std::array<bool, kSurfaces> saturated{};  // u outside (or on) the bounds given
};

class Allocator {
 public:
  explicit Allocator(const EffectivenessMatrix& Z) : Z_(Z) {}
  virtual ~Allocator() = default;
  virtual AllocationResult allocate(const AxisVector& v, const AllocationBounds& bounds) = 0;
  virtual std::string name() const = 0;
  const EffectivenessMatrix& effectiveness() const { return Z_; }
  // Replaces Z (reconfiguration scales or zeroes columns); allocators recompute what they cache.
  virtual void set_effectiveness(const EffectivenessMatrix& Z) { Z_ = Z; }

 protected:
  // Fills allocation_error and saturated for u.
  AllocationResult finish(const SurfaceVector& u, const AxisVector& v, const AllocationBounds& bounds) const;
  EffectivenessMatrix Z_;
};

// Weighted pseudo-inverse, eq. 13-14: u = W Z^T (Z W Z^T)^-1 v, W = B^-2 (A6: B = I).
// Minimises ||B u|| subject to Z u = v.
// Z W Z^T may be singular once reconfiguration zeroes columns: the gain is then the weighted
// minimum-norm least-squares solution W^1/2 (Z W^1/2)^+ (complete orthogonal decomposition).
class WeightedPseudoInverse final : public Allocator {
 public:
  WeightedPseudoInverse(const EffectivenessMatrix& Z, const SurfaceVector& B_diagonal);
  AllocationResult allocate(const AxisVector& v, const AllocationBounds& bounds) override;
  std::string name() const override { return "pseudo_inverse"; }
  void set_effectiveness(const EffectivenessMatrix& Z) override;
  // The m x n gain matrix W Z^T (Z W Z^T)^-1.
  const Eigen::Matrix<double, kSurfaces, kAxes>& gain() const { return gain_; }
  const SurfaceMatrix& weight() const { return W_; }

 private:
  SurfaceMatrix W_;
  Eigen::Matrix<double, kSurfaces, kAxes> gain_;
};

// The weighted minimum-norm solution of Z u = v over the columns in `free` (others 0), for the
// weights W = B^-2: u = W Z_f^T (Z_f W Z_f^T)^+ v. Shared by the pseudo-inverse family.
SurfaceVector weighted_min_norm(const EffectivenessMatrix& Z, const SurfaceVector& B_diagonal,
                                const std::array<bool, kSurfaces>& free, const AxisVector& v);

// Redistributed pseudo-inverse (cascaded generalised inverse, as in QCAT's cgi_alloc): solve with
// the pseudo-inverse; clip each surface that leaves its box and fix it there; re-solve for the
// remainder with the free surfaces; repeat until every free surface is inside its box.
class RedistributedPseudoInverse final : public Allocator {
 public:
  RedistributedPseudoInverse(const EffectivenessMatrix& Z, const SurfaceVector& B_diagonal);
  AllocationResult allocate(const AxisVector& v, const AllocationBounds& bounds) override;
  std::string name() const override { return "redistributed_pseudo_inverse"; }

 private:
  SurfaceVector B_;
};

struct WlsParameters {
  SurfaceVector W_u_diagonal = SurfaceVector::Ones();  // weights on u - u_d
  AxisVector W_v_diagonal = AxisVector::Ones();        // weights on Z u - v
  double gamma = 1e6;                                  // priority of Z u = v over small u
  SurfaceVector u_desired = SurfaceVector::Zero();     // u_d
  int max_iterations = 100;
};

// Weighted least squares by active set (QCAT's wls_alloc, Haerkegaard 2002):
//   min ||W_u (u - u_d)||^2 + gamma ||W_v (Z u - v)||^2   subject to lower <= u <= upper.
// Warm-started from the previous solution and working set. Exact for this strictly convex QP when
// it terminates (a feasible point whose multipliers are all non-negative).
class WlsAllocator final : public Allocator {
 public:
  WlsAllocator(const EffectivenessMatrix& Z, const WlsParameters& params);
  AllocationResult allocate(const AxisVector& v, const AllocationBounds& bounds) override;
  std::string name() const override { return "wls"; }
  int last_iterations() const { return iterations_; }

 private:
  WlsParameters p_;
  SurfaceVector u_ = SurfaceVector::Zero();
  std::array<int, kSurfaces> working_{};  // -1 at lower, +1 at upper, 0 free
  int iterations_ = 0;
};

// The box for constrained allocators at a step: position limits intersected with the rate box
// around the previous commands.
AllocationBounds allocation_bounds(const std::array<SurfaceLimits, kSurfaces>& limits,
                                   const SurfaceVector& previous_command, double dt_s);

// An allocator plus the memory it needs between steps (its previous command, for the rate box).
// The allocator service and the in-process loop both allocate through this.
// With reconfiguration on, it also flies around known faults (SPEC §5): a surface's column is scaled
// by its effectiveness (0 for a float), and a stuck or hard-over surface is fixed at its position,
// its contribution moved to the right-hand side.
struct SurfaceAllocationHealth {
  double effectiveness = 1.0;
  bool position_fixed = false;
  double fixed_position_rad = 0.0;
};

class AllocationStage {
 public:
  AllocationStage(std::unique_ptr<Allocator> allocator, const std::array<SurfaceLimits, kSurfaces>& limits,
                  bool reconfiguration = false);
  AllocationResult allocate(const AxisVector& v, double dt_s);
  // Health of one surface, used from the next allocation on (ignored when reconfiguration is off).
  void set_health(int surface, const SurfaceAllocationHealth& h);
  bool reconfiguration() const { return reconfiguration_; }
  Allocator& allocator() { return *allocator_; }
  const SurfaceVector& previous_command() const { return previous_; }
  // Restarts the rate box from these commands (clipped to the position limits): an allocator that
  // joins a running loop, or resumes after its input stopped, starts from where the surfaces are.
  void restart_from(const SurfaceVector& command_rad);
  // Another allocator from the next allocation on, with the same health and rate box.
  void replace_allocator(std::unique_ptr<Allocator> allocator);

 private:
  void apply_health();

  std::unique_ptr<Allocator> allocator_;
  EffectivenessMatrix nominal_Z_;
  std::array<SurfaceLimits, kSurfaces> limits_;
  bool reconfiguration_;
  std::array<SurfaceAllocationHealth, kSurfaces> health_{};
  bool any_fixed_ = false;
  SurfaceVector previous_ = SurfaceVector::Zero();  // last command, clipped to its step's box (position and rate)
};

}  // namespace fcs
