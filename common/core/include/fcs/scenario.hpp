// A whole run, as plain data: what the config loader produces and what every part consumes.
#pragma once

#include "fcs/actuator.hpp"
#include "fcs/allocator.hpp"
#include "fcs/controller.hpp"
#include "fcs/design.hpp"
#include "fcs/fault.hpp"
#include "fcs/fdir.hpp"
#include "fcs/model.hpp"
#include "fcs/parameters.hpp"
#include "fcs/reference.hpp"

#include <memory>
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

// One watch of an fdir preset's table (WatchComparison and its semantics: fcs/fdir.hpp).
struct FdirWatch {
  std::string name;
  std::string topic;  // a watchable loop topic (node::watchable_topics)
  std::string field;  // its leaf path in idl/fcs.idl ("x[0]", "residual_rad[2]")
  int field_index = 0;
  std::string unit;  // the field's SI unit, for messages
  WatchComparison comparison = WatchComparison::kGreater;
  double limit = 0.0;  // in the field's SI unit
  int persistence_steps = 1;
  double stale_age_ms = 0.0;
  int action = 0;  // index into FdirConfig::actions
};

// What a firing watch does: raise an event; or, in active mode and through the diagnosis the allocator
// reads (reconfiguration: detected), isolate a surface with a condition the allocator flies around,
// park a surface (the allocator holds it at its fail-safe position), or switch the allocator preset.
// An action fires at most once per cooldown.
enum class FdirActionType { kEvent, kReconfigure, kPark, kSwitchAllocator };
struct FdirAction {
  std::string name;
  FdirActionType type = FdirActionType::kEvent;
  fcs::Severity severity = fcs::Severity::kWarning;
  int surface = -1;                                       // reconfigure, park
  SurfaceCondition condition = SurfaceCondition::kStuck;  // reconfigure: stuck (fixed where it is) or floating
  std::optional<AllocatorConfig> allocator;               // switch_allocator: the preset switched to
  double cooldown_ms = 0.0;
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
  double step_s = 0.001;  // dt
  // Run-time parameter changes the scenario schedules (parameter_changes:), in step order.
  std::vector<ParameterChange> parameter_changes;
  // The tunable keys and how to check and apply a change (the config schema's); null: a scenario
  // built in code, whose parameters cannot change.
  std::shared_ptr<const ParameterSchema> parameters;
  std::int64_t steps() const;  // round(duration / dt)
};

// The controller design parameters a scenario implies (phi from the actuator preset, B from the allocator).
DesignParameters design_parameters(const Scenario& s);

}  // namespace fcs
