// The loop samples the nodes exchange: the fields of the IDL topic types (idl/fcs.idl) as core
// types. The DDS adapters translate them one to one, so a value crosses the bus bit for bit.
#pragma once

#include "fcs/allocator.hpp"
#include "fcs/controller.hpp"
#include "fcs/fault.hpp"
#include "fcs/fdir.hpp"
#include "fcs/node/node.hpp"
#include "fcs/types.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace fcs::node {

// What produced a loop sample: the reference, virtual command and surface command of its step. Each
// stage passes it on (virtual_command: r; surface_command: r, v; surface_state: r, v, u), so the
// plant's trace row of step k comes from fcs/surface_state alone.
struct Lineage {
  AxisVector r = AxisVector::Zero();
  AxisVector v = AxisVector::Zero();
  SurfaceVector u = SurfaceVector::Zero();
};

struct StateSample {  // fcs/aircraft_state
  std::int64_t step = 0;
  double t_s = 0.0;
  StateVector x = StateVector::Zero();
};

struct ReferenceSample {  // fcs/reference
  std::int64_t step = 0;
  double t_s = 0.0;
  AxisVector r = AxisVector::Zero();
};

struct VirtualCommandSample {  // fcs/virtual_command
  std::int64_t step = 0;
  double t_s = 0.0;
  AxisVector v = AxisVector::Zero();
  ControllerDiagnostics diag;
  AxisVector r = AxisVector::Zero();  // lineage: the reference tracked
};

struct SurfaceCommandSample {  // fcs/surface_command
  std::int64_t step = 0;
  double t_s = 0.0;
  AllocationResult allocation;
  Lineage lineage;  // r, v (u is allocation.u)
};

struct SurfaceStateSample {  // fcs/surface_state
  std::int64_t step = 0;
  double t_s = 0.0;
  SurfaceVector gamma = SurfaceVector::Zero();
  bool failsafe = false;
  // Each surface's health after the step, for the allocator's reconfiguration (fixed position in rad of gamma).
  std::array<double, kSurfaces> effectiveness{1.0, 1.0, 1.0, 1.0, 1.0};
  std::array<bool, kSurfaces> position_fixed{};
  std::array<double, kSurfaces> fixed_position_rad{};
  Lineage lineage;  // r, v and the command u the surfaces followed
};

struct SurfaceDiagnosisSample {  // fcs/surface_diagnosis
  std::int64_t step = 0;
  double t_s = 0.0;
  std::array<SurfaceDiagnosis, kSurfaces> surfaces{};
  int allocator_action = -1;  // the switch_allocator action in force (index in the fdir preset's actions), -1: none
};

// fcs/surface_health: one surface's health and fault-command acknowledgement.
struct SurfaceHealthReport {
  int surface = 0;
  std::int64_t step = -1;
  double t_s = 0.0;
  std::optional<FaultType> active_fault;
  std::uint64_t fault_command_id = 0;
  double effectiveness = 1.0;
  bool position_fixed = false;
  double fixed_position_rad = 0.0;
  bool failsafe = false;
  double failsafe_position_rad = 0.0;
  double position_rad = 0.0;
  std::string detail;
  std::uint64_t last_command_id = 0;
  bool last_command_refused = false;
};

// fcs/fault_command, decoded: the surface and spec, or why it cannot be one.
struct FaultCommandSample {
  std::string surface_name;
  int surface = -1;  // index in kSurfaceNames, -1: unknown
  std::uint64_t command_id = 0;
  bool clear = false;  // FAULT_NONE
  FaultSpec spec;
  std::string error;        // non-empty: unknown surface or type
  bool non_finite = false;  // a number in the command is NaN or Inf
};

// Another service as its latest fcs/service_status told it.
struct PeerStatus {
  ServiceState state = ServiceState::kStarting;
  std::string detail;
  std::int64_t last_step = -1;        // its last loop output (LoopStats.last_step)
  std::uint64_t deadline_misses = 0;  // requested + offered
  std::string final_report;           // the adapter's one-line account of its counters, for the plant's log
};

}  // namespace fcs::node
