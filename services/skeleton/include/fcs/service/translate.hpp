// Translators between the IDL topic types (fcs::msg) and the core types. Doubles are copied as they
// are, so a value crosses the bus bit for bit (CDR does not alter IEEE doubles).
#pragma once

#include "fcs/allocator.hpp"
#include "fcs/controller.hpp"
#include "fcs/fault.hpp"
#include "fcs/idl/fcs.h"
#include "fcs/node/samples.hpp"
#include "fcs/types.hpp"

#include <array>
#include <cstdint>
#include <string>

namespace fcs::service {

// A default-valued sample. fastddsgen's default constructors re-register every type object each time
// (a lock and map look-ups per call); copying a prototype avoids that on the per-step path.
template <class T>
T blank() {
  static const T prototype;
  return prototype;
}

template <int N>
Eigen::Matrix<double, N, 1> to_vector(const std::array<double, static_cast<std::size_t>(N)>& a) {
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = a[static_cast<std::size_t>(i)];
  return v;
}
template <int N>
std::array<double, static_cast<std::size_t>(N)> to_array(const Eigen::Matrix<double, N, 1>& v) {
  std::array<double, static_cast<std::size_t>(N)> a{};
  for (int i = 0; i < N; ++i) a[static_cast<std::size_t>(i)] = v[i];
  return a;
}

inline StateVector state_of(const msg::AircraftState& s) { return to_vector<kStates>(s.x()); }
inline AxisVector reference_of(const msg::Reference& s) { return to_vector<kAxes>(s.r()); }
inline AxisVector virtual_command_of(const msg::VirtualCommand& s) { return to_vector<kAxes>(s.v()); }
inline SurfaceVector surface_command_of(const msg::SurfaceCommand& s) { return to_vector<kSurfaces>(s.u()); }
inline SurfaceVector surface_state_of(const msg::SurfaceState& s) { return to_vector<kSurfaces>(s.gamma()); }
// Every sample a service reported rejected, whatever the reason.
inline std::uint64_t rejected_total(const msg::ServiceStatus& s) {
  return s.rejected_non_finite() + s.rejected_out_of_range() + s.rejected_stale() + s.rejected_duplicate() +
         s.rejected_out_of_sequence() + s.rejected_malformed() + s.rejected_unexpected_writer();
}

// What produced a loop sample (its r, v, u), as the nodes pass it on.
using Lineage = node::Lineage;
inline Lineage lineage_of(const msg::VirtualCommand& s) {
  return {to_vector<kAxes>(s.r()), to_vector<kAxes>(s.v()), SurfaceVector::Zero()};
}
inline Lineage lineage_of(const msg::SurfaceCommand& s) {
  return {to_vector<kAxes>(s.r()), to_vector<kAxes>(s.v()), to_vector<kSurfaces>(s.u())};
}
inline Lineage lineage_of(const msg::SurfaceState& s) {
  return {to_vector<kAxes>(s.r()), to_vector<kAxes>(s.v()), to_vector<kSurfaces>(s.u())};
}

msg::AircraftState make_aircraft_state(std::int64_t step, double t_s, const StateVector& x,
                                       std::int64_t publish_time_ns);
msg::Reference make_reference(std::int64_t step, double t_s, const AxisVector& r);
// r: the reference the command tracks (its lineage).
msg::VirtualCommand make_virtual_command(std::int64_t step, double t_s, const AxisVector& v,
                                         const ControllerDiagnostics& diag, const AxisVector& r);
// from: the virtual command's lineage (r) and the virtual command allocated (v).
msg::SurfaceCommand make_surface_command(std::int64_t step, double t_s, const AllocationResult& a, const Lineage& from);
// health: each surface's health after the step (healthy when null), carried for the allocator.
// lineage: r, v and the command u the surfaces followed.
msg::SurfaceState make_surface_state(std::int64_t step, double t_s, const SurfaceVector& gamma, bool failsafe,
                                     const Lineage& lineage,
                                     const std::array<SurfaceHealth, kSurfaces>* health = nullptr);
// The allocation health of surface i carried by a surface state (fixed position in command units).
SurfaceAllocationHealth allocation_health_of(const msg::SurfaceState& s, int i, double actuator_slope);

// IDL sample <-> node sample, field for field.
node::StateSample sample_of(const msg::AircraftState& s);
node::ReferenceSample sample_of(const msg::Reference& s);
node::VirtualCommandSample sample_of(const msg::VirtualCommand& s);
node::SurfaceCommandSample sample_of(const msg::SurfaceCommand& s);
node::SurfaceStateSample sample_of(const msg::SurfaceState& s);
node::FaultCommandSample sample_of(const msg::FaultCommand& c);
node::SurfaceDiagnosisSample sample_of(const msg::SurfaceDiagnosis& s);
node::EventRecord sample_of(const msg::Event& e);
msg::Reference to_msg(const node::ReferenceSample& s);
msg::VirtualCommand to_msg(const node::VirtualCommandSample& s);
msg::SurfaceCommand to_msg(const node::SurfaceCommandSample& s);
msg::SurfaceState to_msg(const node::SurfaceStateSample& s);
msg::SurfaceHealth to_msg(const node::SurfaceHealthReport& h);
msg::SurfaceDiagnosis to_msg(const node::SurfaceDiagnosisSample& s);
msg::Event to_msg(const node::EventRecord& e, std::uint64_t serial);

// fcs/fault_command <-> the core's fault spec. The spec's id is the command_id in decimal.
struct FaultRequest {
  int surface = -1;    // index in kSurfaceNames
  bool clear = false;  // FAULT_NONE
  FaultSpec spec;
  std::string error;  // non-empty: unknown surface or type (the spec is then meaningless)
};
FaultRequest fault_request_of(const msg::FaultCommand& c);
msg::FaultCommand make_fault_command(const std::string& surface, std::uint64_t command_id, bool clear,
                                     const FaultSpec& spec);
msg::FaultType fault_type_msg(const std::optional<FaultType>& t);  // nullopt: FAULT_NONE
std::optional<FaultType> fault_type_of(msg::FaultType t);          // FAULT_NONE (or unknown): nullopt
const char* fault_type_msg_name(msg::FaultType t);                 // "none", "stuck", ...

}  // namespace fcs::service
