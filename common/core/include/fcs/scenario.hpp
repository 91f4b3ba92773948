// A whole run, as plain data: what the config loader produces and what every part consumes.
#pragma once

#include "fcs/actuator.hpp"
#include "fcs/allocator.hpp"
#include "fcs/controller.hpp"
#include "fcs/design.hpp"
#include "fcs/fault.hpp"
#include "fcs/model.hpp"
#include "fcs/reference.hpp"

#include <string>
#include <vector>

namespace fcs {

enum class AllocatorKind { kPseudoInverse, kRedistributedPseudoInverse, kWls };
enum class ControllerKind { kAdaptiveNn, kBaseline };

struct AllocatorConfig {
  std::string name;  // preset name, e.g. "pseudo_inverse"
  AllocatorKind kind = AllocatorKind::kPseudoInverse;
  SurfaceVector B_diagonal = SurfaceVector::Ones();  // A6 (pseudo-inverse family); also W = B^-2 in the design
  WlsParameters wls;                                 // kWls
  bool reconfiguration = false;                      // fly around known faults (SPEC §5)
};

struct ControllerConfig {
  std::string name;  // preset name, e.g. "adaptive_nn_sign"
  ControllerKind kind = ControllerKind::kAdaptiveNn;
  double k1 = 1.5;
  StateVector J_diagonal = StateVector::Ones();
  double max_riccati_relative_residual = 1e-9;
  AdaptiveNnParameters adaptive;  // used by kAdaptiveNn
};

struct ScheduledFault {
  int surface = 0;
  FaultSpec spec;
};

struct Scenario {
  std::string name;
  std::string source_file;  // where it was loaded from (for messages)
  AircraftModel aircraft;
  std::string actuator_preset_name;
  ActuatorPreset actuator;
  AllocatorConfig allocator;
  ControllerConfig controller;
  ReferenceProfile reference;
  std::vector<ScheduledFault> faults;
  StateVector initial_state = StateVector::Zero();
  double duration_s = 20.0;
  double step_s = 0.001;       // dt
  std::int64_t steps() const;  // round(duration / dt)
};

// The controller design parameters a scenario implies (phi from the actuator preset, B from the allocator).
DesignParameters design_parameters(const Scenario& s);

}  // namespace fcs
