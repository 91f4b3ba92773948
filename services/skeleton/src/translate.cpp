#include "fcs/service/translate.hpp"

#include "fcs/closed_loop.hpp"

#include <cmath>

namespace fcs::service {

msg::AircraftState make_aircraft_state(std::int64_t step, double t_s, const StateVector& x,
                                       std::int64_t publish_time_ns) {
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
                                         const ControllerDiagnostics& diag, const AxisVector& r) {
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
  s.r(to_array<kAxes>(r));
  return s;
}

msg::SurfaceCommand make_surface_command(std::int64_t step, double t_s, const AllocationResult& a,
                                         const Lineage& from) {
  msg::SurfaceCommand s = blank<msg::SurfaceCommand>();
  s.step(step);
  s.sim_time_s(t_s);
  s.u(to_array<kSurfaces>(a.u));
  s.allocation_error(a.allocation_error);
  std::array<bool, kSurfaces> saturated{};
  for (std::size_t i = 0; i < saturated.size(); ++i) saturated[i] = a.saturated[i];
  s.saturated(saturated);
  s.r(to_array<kAxes>(from.r));
  s.v(to_array<kAxes>(from.v));
  return s;
}

msg::SurfaceState make_surface_state(std::int64_t step, double t_s, const SurfaceVector& gamma, bool failsafe,
                                     const Lineage& lineage, const std::array<SurfaceHealth, kSurfaces>* health) {
  msg::SurfaceState s = blank<msg::SurfaceState>();
  s.step(step);
  s.sim_time_s(t_s);
  s.gamma(to_array<kSurfaces>(gamma));
  s.failsafe(failsafe);
  std::array<double, kSurfaces> eff{}, fixed_pos{};
  std::array<bool, kSurfaces> fixed{};
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    eff[i] = health ? (*health)[i].effectiveness : 1.0;
    fixed[i] = health ? (*health)[i].position_fixed : false;
    fixed_pos[i] = health ? (*health)[i].fixed_position_rad : 0.0;
  }
  s.effectiveness(eff);
  s.position_fixed(fixed);
  s.fixed_position_rad(fixed_pos);
  s.r(to_array<kAxes>(lineage.r));
  s.v(to_array<kAxes>(lineage.v));
  s.u(to_array<kSurfaces>(lineage.u));
  return s;
}

SurfaceAllocationHealth allocation_health_of(const msg::SurfaceState& s, int i, double actuator_slope) {
  SurfaceHealth h;
  const auto j = static_cast<std::size_t>(i);
  h.effectiveness = s.effectiveness()[j];
  h.position_fixed = s.position_fixed()[j];
  h.fixed_position_rad = s.fixed_position_rad()[j];
  return allocation_health(h, actuator_slope);
}

FaultRequest fault_request_of(const msg::FaultCommand& c) {
  FaultRequest r;
  const std::string surface = c.surface().to_string();
  r.surface = surface_index(surface);
  if (r.surface < 0) {
    r.error = "unknown surface '" + surface + "'";
    return r;
  }
  const int t = static_cast<int>(c.type());
  if (t < static_cast<int>(msg::FAULT_NONE) || t > static_cast<int>(msg::FAULT_OSCILLATION)) {
    r.error = "unknown fault type " + std::to_string(t);
    return r;
  }
  r.clear = c.type() == msg::FAULT_NONE;
  FaultSpec& f = r.spec;
  if (!r.clear) f.type = static_cast<FaultType>(t - 1);
  f.id = std::to_string(c.command_id());
  f.activation_s = c.activation_time_s();
  f.duration_s = c.duration_s();
  if (c.stuck_at_given_angle()) f.angle_rad = c.stuck_angle_rad();
  const int d = static_cast<int>(c.hardover_direction());
  if (d < 0 || d > 2) {
    r.error = "unknown hard-over direction " + std::to_string(d);
    return r;
  }
  f.hardover = static_cast<HardoverDirection>(d);
  f.factor = c.factor();
  f.bias_rad = c.bias_rad();
  f.growth_rad = c.growth_rad();
  const int m = static_cast<int>(c.oscillation_mode());
  if (m < 0 || m > 1) {
    r.error = "unknown oscillation mode " + std::to_string(m);
    return r;
  }
  f.oscillation = static_cast<OscillationMode>(m);
  f.amplitude_rad = c.oscillation_amplitude_rad();
  f.frequency_hz = c.oscillation_frequency_hz();
  return r;
}

msg::FaultCommand make_fault_command(const std::string& surface, std::uint64_t command_id, bool clear,
                                     const FaultSpec& f) {
  msg::FaultCommand c;
  c.surface(surface);
  c.command_id(command_id);
  c.type(clear ? msg::FAULT_NONE : static_cast<msg::FaultType>(static_cast<int>(f.type) + 1));
  c.activation_time_s(f.activation_s);
  c.duration_s(f.duration_s);
  c.stuck_at_given_angle(f.angle_rad.has_value());
  c.stuck_angle_rad(f.angle_rad.value_or(0.0));
  c.hardover_direction(static_cast<msg::HardoverDirection>(static_cast<int>(f.hardover)));
  c.factor(f.factor);
  c.bias_rad(f.bias_rad);
  c.growth_rad(f.growth_rad);
  c.oscillation_mode(static_cast<msg::OscillationMode>(static_cast<int>(f.oscillation)));
  c.oscillation_amplitude_rad(f.amplitude_rad);
  c.oscillation_frequency_hz(f.frequency_hz);
  return c;
}

msg::FaultType fault_type_msg(const std::optional<FaultType>& t) {
  return t ? static_cast<msg::FaultType>(static_cast<int>(*t) + 1) : msg::FAULT_NONE;
}

std::optional<FaultType> fault_type_of(msg::FaultType t) {
  const int i = static_cast<int>(t);
  if (i < 1 || i > static_cast<int>(msg::FAULT_OSCILLATION)) return std::nullopt;
  return static_cast<FaultType>(i - 1);
}

const char* fault_type_msg_name(msg::FaultType t) {
  if (t == msg::FAULT_NONE) return "none";
  const int i = static_cast<int>(t);
  if (i < 1 || i > static_cast<int>(msg::FAULT_OSCILLATION)) return "unknown";
  return fault_type_name(static_cast<FaultType>(i - 1));
}

node::StateSample sample_of(const msg::AircraftState& s) { return {s.step(), s.sim_time_s(), state_of(s)}; }

node::ReferenceSample sample_of(const msg::Reference& s) { return {s.step(), s.sim_time_s(), reference_of(s)}; }

node::VirtualCommandSample sample_of(const msg::VirtualCommand& s) {
  node::VirtualCommandSample v;
  v.step = s.step();
  v.t_s = s.sim_time_s();
  v.v = to_vector<kAxes>(s.v());
  v.diag.v_linear = to_vector<kAxes>(s.v_linear());
  v.diag.v_nn = to_vector<kAxes>(s.v_nn());
  v.diag.v_robust = to_vector<kAxes>(s.v_robust());
  v.diag.eta = to_vector<kAxes>(s.eta());
  v.diag.reference_state = to_vector<kStates>(s.reference_state());
  v.diag.weight_norm = s.weight_norm();
  v.r = to_vector<kAxes>(s.r());
  return v;
}

node::SurfaceCommandSample sample_of(const msg::SurfaceCommand& s) {
  node::SurfaceCommandSample c;
  c.step = s.step();
  c.t_s = s.sim_time_s();
  c.allocation.u = to_vector<kSurfaces>(s.u());
  c.allocation.allocation_error = s.allocation_error();
  for (std::size_t i = 0; i < kSurfaces; ++i) c.allocation.saturated[i] = s.saturated()[i];
  c.lineage = lineage_of(s);
  return c;
}

node::SurfaceStateSample sample_of(const msg::SurfaceState& s) {
  node::SurfaceStateSample g;
  g.step = s.step();
  g.t_s = s.sim_time_s();
  g.gamma = surface_state_of(s);
  g.failsafe = s.failsafe();
  g.effectiveness = s.effectiveness();
  g.position_fixed = s.position_fixed();
  g.fixed_position_rad = s.fixed_position_rad();
  g.lineage = lineage_of(s);
  return g;
}

node::FaultCommandSample sample_of(const msg::FaultCommand& c) {
  const FaultRequest r = fault_request_of(c);
  node::FaultCommandSample f;
  f.surface_name = c.surface().to_string();
  f.surface = r.surface;
  f.command_id = c.command_id();
  f.clear = r.clear;
  f.spec = r.spec;
  f.error = r.error;
  for (double x : {c.activation_time_s(), c.duration_s(), c.stuck_angle_rad(), c.factor(), c.bias_rad(), c.growth_rad(),
                   c.oscillation_amplitude_rad(), c.oscillation_frequency_hz()}) {
    f.non_finite = f.non_finite || !std::isfinite(x);
  }
  return f;
}

msg::Reference to_msg(const node::ReferenceSample& s) { return make_reference(s.step, s.t_s, s.r); }

msg::VirtualCommand to_msg(const node::VirtualCommandSample& s) {
  return make_virtual_command(s.step, s.t_s, s.v, s.diag, s.r);
}

msg::SurfaceCommand to_msg(const node::SurfaceCommandSample& s) {
  return make_surface_command(s.step, s.t_s, s.allocation, s.lineage);
}

msg::SurfaceState to_msg(const node::SurfaceStateSample& s) {
  msg::SurfaceState m = blank<msg::SurfaceState>();
  m.step(s.step);
  m.sim_time_s(s.t_s);
  m.gamma(to_array<kSurfaces>(s.gamma));
  m.failsafe(s.failsafe);
  m.effectiveness(s.effectiveness);
  m.position_fixed(s.position_fixed);
  m.fixed_position_rad(s.fixed_position_rad);
  m.r(to_array<kAxes>(s.lineage.r));
  m.v(to_array<kAxes>(s.lineage.v));
  m.u(to_array<kSurfaces>(s.lineage.u));
  return m;
}

msg::SurfaceHealth to_msg(const node::SurfaceHealthReport& r) {
  msg::SurfaceHealth h = blank<msg::SurfaceHealth>();
  h.surface(std::string(kSurfaceNames[static_cast<std::size_t>(r.surface)]));
  h.step(r.step);
  h.sim_time_s(r.t_s);
  h.active_fault(fault_type_msg(r.active_fault));
  h.fault_command_id(r.fault_command_id);
  h.effectiveness(r.effectiveness);
  h.position_fixed(r.position_fixed);
  h.fixed_position_rad(r.fixed_position_rad);
  h.failsafe(r.failsafe);
  h.failsafe_position_rad(r.failsafe_position_rad);
  h.position_rad(r.position_rad);
  h.detail(r.detail.substr(0, 255));
  h.last_command_id(r.last_command_id);
  h.last_command_refused(r.last_command_refused);
  return h;
}

node::SurfaceDiagnosisSample sample_of(const msg::SurfaceDiagnosis& s) {
  node::SurfaceDiagnosisSample d;
  d.step = s.step();
  d.t_s = s.sim_time_s();
  for (std::size_t i = 0; i < d.surfaces.size(); ++i) {
    SurfaceDiagnosis& x = d.surfaces[i];
    x.condition = static_cast<SurfaceCondition>(s.condition()[i]);
    x.confidence = s.confidence()[i];
    x.detected_step = s.detected_step()[i];
    x.position_rad = s.position_rad()[i];
    x.residual_rad = s.residual_rad()[i];
    x.stuck_position_rad = s.stuck_position_rad()[i];
    x.effectiveness = s.effectiveness()[i];
    x.rate_fraction = s.rate_fraction()[i];
    x.parked = s.parked()[i];
  }
  d.allocator_action = s.allocator_action();
  return d;
}

msg::SurfaceDiagnosis to_msg(const node::SurfaceDiagnosisSample& d) {
  msg::SurfaceDiagnosis m = blank<msg::SurfaceDiagnosis>();
  m.step(d.step);
  m.sim_time_s(d.t_s);
  for (std::size_t i = 0; i < d.surfaces.size(); ++i) {
    const SurfaceDiagnosis& x = d.surfaces[i];
    m.condition()[i] = static_cast<std::uint32_t>(x.condition);
    m.confidence()[i] = x.confidence;
    m.detected_step()[i] = x.detected_step;
    m.position_rad()[i] = x.position_rad;
    m.residual_rad()[i] = x.residual_rad;
    m.stuck_position_rad()[i] = x.stuck_position_rad;
    m.effectiveness()[i] = x.effectiveness;
    m.rate_fraction()[i] = x.rate_fraction;
    m.parked()[i] = x.parked;
  }
  m.allocator_action(d.allocator_action);
  return m;
}

node::EventRecord sample_of(const msg::Event& e) {
  node::EventRecord r;
  r.id = static_cast<node::EventId>(e.id());
  r.severity = static_cast<node::Severity>(e.severity());
  r.source = e.source().to_string();
  r.step = e.step();
  r.t_s = e.sim_time_s();
  r.surface = surface_index(e.surface().to_string());
  r.condition = e.condition().to_string();
  r.text = e.text().to_string();
  return r;
}

msg::Event to_msg(const node::EventRecord& r, std::uint64_t serial) {
  msg::Event e = blank<msg::Event>();
  e.serial(serial);
  e.id(static_cast<msg::EventId>(r.id));
  e.severity(static_cast<msg::EventSeverity>(r.severity));
  e.source(r.source.substr(0, 32));
  e.step(r.step);
  e.sim_time_s(r.t_s);
  if (r.surface >= 0) e.surface(std::string(kSurfaceNames[static_cast<std::size_t>(r.surface)]));
  e.condition(r.condition.substr(0, 32));
  e.text(r.text.substr(0, 256));
  return e;
}

}  // namespace fcs::service
