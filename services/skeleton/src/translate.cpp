#include "fcs/service/translate.hpp"

namespace fcs::service {

msg::AircraftState make_aircraft_state(std::int64_t step, double t_s, const StateVector& x, std::int64_t publish_time_ns) {
  msg::AircraftState s = blank<msg::AircraftState>();
  s.step(step);
  s.sim_time_s(t_s);
  s.x(to_array<kStates>(x));
  s.publish_time_ns(publish_time_ns);
  return s;
}

msg::Reference make_reference(std::int64_t step, double t_s, const AxisVector& r) {
  msg::Reference s = blank<msg::Reference>();
  s.step(step);
  s.sim_time_s(t_s);
  s.r(to_array<kAxes>(r));
  return s;
}

msg::VirtualCommand make_virtual_command(std::int64_t step, double t_s, const AxisVector& v,
                                         const ControllerDiagnostics& diag) {
  msg::VirtualCommand s = blank<msg::VirtualCommand>();
  s.step(step);
  s.sim_time_s(t_s);
  s.v(to_array<kAxes>(v));
  s.v_linear(to_array<kAxes>(diag.v_linear));
  s.v_nn(to_array<kAxes>(diag.v_nn));
  s.v_robust(to_array<kAxes>(diag.v_robust));
  s.eta(to_array<kAxes>(diag.eta));
  s.reference_state(to_array<kStates>(diag.reference_state));
  s.weight_norm(diag.weight_norm);
  return s;
}

msg::SurfaceCommand make_surface_command(std::int64_t step, double t_s, const AllocationResult& a) {
  msg::SurfaceCommand s = blank<msg::SurfaceCommand>();
  s.step(step);
  s.sim_time_s(t_s);
  s.u(to_array<kSurfaces>(a.u));
  s.allocation_error(a.allocation_error);
  std::array<bool, kSurfaces> saturated{};
  for (std::size_t i = 0; i < saturated.size(); ++i) saturated[i] = a.saturated[i];
  s.saturated(saturated);
  return s;
}

msg::SurfaceState make_surface_state(std::int64_t step, double t_s, const SurfaceVector& gamma, bool failsafe) {
  msg::SurfaceState s = blank<msg::SurfaceState>();
  s.step(step);
  s.sim_time_s(t_s);
  s.gamma(to_array<kSurfaces>(gamma));
  s.failsafe(failsafe);
  return s;
}

}  // namespace fcs::service
