// The samples the nodes exchange are the IDL's topic types as plain C++ (fcs/bus/types.hpp, generated
// from idl/fcs.idl): a value crosses the bus bit for bit. This file holds what the nodes read from and
// write into them in core terms (vectors, allocation results, fault specs, diagnoses, events).
#pragma once

#include "fcs/allocator.hpp"
#include "fcs/bus/types.hpp"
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
Lineage lineage_of(const bus::VirtualCommand& s);  // r, v
Lineage lineage_of(const bus::SurfaceCommand& s);  // r, v, u
Lineage lineage_of(const bus::SurfaceState& s);    // r, v, u

// x_k as fcs/aircraft_state carries it (publish_time_ns is the transport's, 0 here).
bus::AircraftState state_sample(std::int64_t step, double t_s, const StateVector& x);
inline StateVector state_of(const bus::AircraftState& s) { return to_vector<kStates>(s.x); }

// The controller's output and its terms.
bus::VirtualCommand virtual_command_sample(std::int64_t step, double t_s, const AxisVector& v,
                                           const ControllerDiagnostics& diag, const AxisVector& r);
ControllerDiagnostics diagnostics_of(const bus::VirtualCommand& s);

// The allocator's output, with the lineage it answers (r, v).
bus::SurfaceCommand surface_command_sample(std::int64_t step, double t_s, const AllocationResult& a,
                                           const Lineage& from);
AllocationResult allocation_of(const bus::SurfaceCommand& s);

// gamma_k with each surface's health after the step (every surface healthy when `health` is null)
// and the lineage r, v, u the surfaces followed.
bus::SurfaceState surface_state_sample(std::int64_t step, double t_s, const SurfaceVector& gamma, bool failsafe,
                                       const Lineage& lineage,
                                       const std::array<SurfaceHealth, kSurfaces>* health = nullptr);
// Surface i's health as a surface state carries it.
SurfaceHealth health_of(const bus::SurfaceState& s, int i);

// The FDIR's diagnosis of every surface.
bus::SurfaceDiagnosis diagnosis_sample(std::int64_t step, double t_s,
                                       const std::array<SurfaceDiagnosis, kSurfaces>& surfaces, int allocator_action);
std::array<SurfaceDiagnosis, kSurfaces> diagnoses_of(const bus::SurfaceDiagnosis& s);

// The core's fault types and the IDL's (FAULT_NONE: no fault).
bus::FaultType fault_type_msg(const std::optional<FaultType>& t);
std::optional<FaultType> fault_type_of(bus::FaultType t);  // FAULT_NONE (or unknown): nullopt
const char* fault_type_msg_name(bus::FaultType t);         // "none", "stuck", ...

// fcs/fault_command decoded: the surface and spec, or why it cannot be one. The spec's id is the
// command_id in decimal.
struct FaultRequest {
  std::string surface_name;
  int surface = -1;  // index in kSurfaceNames, -1: unknown
  std::uint64_t command_id = 0;
  bool clear = false;  // FAULT_NONE
  FaultSpec spec;
  std::string error;        // non-empty: an unknown surface, type or option, or a value the IDL does not allow
  bool non_finite = false;  // a number in the command is NaN or Inf
};
FaultRequest fault_request_of(const bus::FaultCommand& c);
bus::FaultCommand fault_command_sample(const std::string& surface, std::uint64_t command_id, bool clear,
                                       const FaultSpec& spec);

// Another service as its latest fcs/service_status told it.
struct PeerStatus {
  ServiceState state = ServiceState::kStarting;
  std::string detail;
  std::int64_t last_step = -1;        // its last loop output (LoopStats.last_step)
  std::uint64_t deadline_misses = 0;  // requested + offered
  std::string final_report;           // its one-line account of its counters, for the plant's log
};
PeerStatus peer_status_of(const bus::ServiceStatus& s);
// Every sample a service reported rejected, whatever the reason.
std::uint64_t rejected_total(const bus::ServiceStatus& s);
// The node's state as the IDL enumerates it (same order), and back.
bus::ServiceState state_msg(ServiceState s);
ServiceState state_of(bus::ServiceState s);

// fcs/event: an event record as the bus carries it (the source's serial), and back. event_of checks
// what the IDL cannot: the surface is one of the five, the condition the kind the event id carries
// (a surface condition, the topic of an input event, the service of a peer event).
bus::Event event_sample(const EventRecord& e, std::uint64_t serial);
std::optional<Verdict> check_event(const bus::Event& e);
EventRecord event_of(const bus::Event& e);  // after check_event

}  // namespace fcs::node
