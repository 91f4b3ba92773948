// A whole run, as plain data: what the config loader produces and what every part consumes.
#pragma once

#include "fcs/actuator.hpp"
#include "fcs/allocator.hpp"
#include "fcs/controller.hpp"
#include "fcs/design.hpp"
#include "fcs/fault.hpp"
#include "fcs/fdir.hpp"
#include "fcs/model.hpp"
#include "fcs/reference.hpp"

#include <optional>
#include <string>
#include <vector>

namespace fcs {

enum class AllocatorKind { kPseudoInverse, kRedistributedPseudoInverse, kWls };
enum class ControllerKind { kAdaptiveNn, kBaseline };

// What the allocator flies around faults from (SPEC §5): nothing, the truth the actuator bank reports
// about the faults it injects, or the FDIR's diagnosis from measurements.
enum class Reconfiguration { kNone, kTruth, kDetected };
const char* reconfiguration_name(Reconfiguration r);  // "none", "truth", "detected"
std::optional<Reconfiguration> reconfiguration_from_name(const std::string& name);

struct AllocatorConfig {
  std::string name;  // preset name, e.g. "pseudo_inverse"
  AllocatorKind kind = AllocatorKind::kPseudoInverse;
  SurfaceVector B_diagonal = SurfaceVector::Ones();          // A6 (pseudo-inverse family); also W = B^-2 in the design
  WlsParameters wls;                                         // kWls
  Reconfiguration reconfiguration = Reconfiguration::kNone;  // fly around faults, and known from what
  bool reconfigures() const { return reconfiguration != Reconfiguration::kNone; }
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

// The run's FDIR (config/fdir/<name>.yaml): absent (name empty) means none.
struct FdirConfig {
  std::string name;
  FdirMode mode = FdirMode::kDisabled;
  FdirDetection detection;
  // Switched to at the first detection (active mode), when set: e.g. wls_fault_tolerant only once a
  // fault is known, so that the nominal flight keeps the plain preset's tracking.
  std::optional<AllocatorConfig> response_allocator;
  std::vector<FdirWatch> watches;
  std::vector<FdirAction> actions;
  bool enabled() const { return mode != FdirMode::kDisabled; }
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
  FdirConfig fdir;
  StateVector initial_state = StateVector::Zero();
  double duration_s = 20.0;
  double step_s = 0.001;       // dt
  std::int64_t steps() const;  // round(duration / dt)
};

// The controller design parameters a scenario implies (phi from the actuator preset, B from the allocator).
DesignParameters design_parameters(const Scenario& s);

}  // namespace fcs
