#include "fcs/scenario.hpp"

#include <cmath>

namespace fcs {

const char* reconfiguration_name(Reconfiguration r) {
  switch (r) {
    case Reconfiguration::kTruth:
      return "truth";
    case Reconfiguration::kDetected:
      return "detected";
    case Reconfiguration::kNone:
      break;
  }
  return "none";
}

std::optional<Reconfiguration> reconfiguration_from_name(const std::string& name) {
  for (Reconfiguration r : {Reconfiguration::kNone, Reconfiguration::kTruth, Reconfiguration::kDetected})
    if (name == reconfiguration_name(r)) return r;
  return std::nullopt;
}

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
