#include "fcs/scenario.hpp"

#include <cmath>

namespace fcs {

std::int64_t Scenario::steps() const { return static_cast<std::int64_t>(std::llround(duration_s / step_s)); }

DesignParameters design_parameters(const Scenario& s) {
  DesignParameters p;
  p.k1 = s.controller.k1;
  p.J_diagonal = s.controller.J_diagonal;
  p.allocation_B_diagonal = s.allocator.B_diagonal;
  p.actuator_slope = s.actuator.slope;
  p.max_riccati_relative_residual = s.controller.max_riccati_relative_residual;
  return p;
}

}  // namespace fcs
