// Guidance: the reference r(t) = [alpha_ref, beta_ref, p_ref] (A10), as a sum of steps.
#pragma once

#include "fcs/types.hpp"

#include <vector>

namespace fcs {

// value (rad or rad/s) on channel `axis` (0 alpha, 1 beta, 2 p) for start <= t < end.
struct ReferenceStep {
  int axis = 0;
  double value = 0.0;
  double start_s = 0.0;
  double end_s = 0.0;
};

class ReferenceProfile {
 public:
  ReferenceProfile() = default;
  explicit ReferenceProfile(std::vector<ReferenceStep> steps) : steps_(std::move(steps)) {}
  AxisVector evaluate(double t_s) const;
  const std::vector<ReferenceStep>& steps() const { return steps_; }

 private:
  std::vector<ReferenceStep> steps_;
};

}  // namespace fcs
