#include "fcs/node/samples.hpp"

#include <fmt/format.h>

#include <cmath>

namespace fcs::node {

namespace {
std::size_t at(int i) { return static_cast<std::size_t>(i); }
}  // namespace

Lineage lineage_of(const bus::VirtualCommand& s) {
  return {to_vector<kAxes>(s.r), to_vector<kAxes>(s.v), SurfaceVector::Zero()};
}
Lineage lineage_of(const bus::SurfaceCommand& s) {
  return {to_vector<kAxes>(s.r), to_vector<kAxes>(s.v), to_vector<kSurfaces>(s.u)};
}
Lineage lineage_of(const bus::SurfaceState& s) {
  return {to_vector<kAxes>(s.r), to_vector<kAxes>(s.v), to_vector<kSurfaces>(s.u)};
}

bus::AircraftState state_sample(std::int64_t step, double t_s, const StateVector& x) {
  bus::AircraftState s;
  s.step = step;
  s.sim_time_s = t_s;
  s.x = to_array<kStates>(x);
  return s;
}

bus::VirtualCommand virtual_command_sample(std::int64_t step, double t_s, const AxisVector& v,
                                           const ControllerDiagnostics& diag, const AxisVector& r) {
  bus::VirtualCommand s;
  s.step = step;
  s.sim_time_s = t_s;
  s.v = to_array<kAxes>(v);
  s.v_linear = to_array<kAxes>(diag.v_linear);
  s.v_nn = to_array<kAxes>(diag.v_nn);
  s.v_robust = to_array<kAxes>(diag.v_robust);
  s.eta = to_array<kAxes>(diag.eta);
  s.reference_state = to_array<kStates>(diag.reference_state);
  s.weight_norm = diag.weight_norm;
  s.r = to_array<kAxes>(r);
  return s;
}

ControllerDiagnostics diagnostics_of(const bus::VirtualCommand& s) {
  ControllerDiagnostics d;
  d.v_linear = to_vector<kAxes>(s.v_linear);
  d.v_nn = to_vector<kAxes>(s.v_nn);
  d.v_robust = to_vector<kAxes>(s.v_robust);
  d.eta = to_vector<kAxes>(s.eta);
  d.reference_state = to_vector<kStates>(s.reference_state);
  d.weight_norm = s.weight_norm;
  return d;
}

bus::SurfaceCommand surface_command_sample(std::int64_t step, double t_s, const AllocationResult& a,
                                           const Lineage& from) {
  bus::SurfaceCommand s;
  s.step = step;
  s.sim_time_s = t_s;
  s.u = to_array<kSurfaces>(a.u);
  s.allocation_error = a.allocation_error;
  s.saturated = a.saturated;
  s.r = to_array<kAxes>(from.r);
  s.v = to_array<kAxes>(from.v);
  return s;
}

AllocationResult allocation_of(const bus::SurfaceCommand& s) {
  AllocationResult a;
  a.u = to_vector<kSurfaces>(s.u);
  a.allocation_error = s.allocation_error;
  a.saturated = s.saturated;
  return a;
}

bus::SurfaceState surface_state_sample(std::int64_t step, double t_s, const SurfaceVector& gamma, bool failsafe,
                                       const Lineage& lineage, const std::array<SurfaceHealth, kSurfaces>* health) {
  bus::SurfaceState s;
  s.step = step;
  s.sim_time_s = t_s;
  s.gamma = to_array<kSurfaces>(gamma);
  s.failsafe = failsafe;
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    s.effectiveness[i] = health ? (*health)[i].effectiveness : 1.0;
    s.position_fixed[i] = health ? (*health)[i].position_fixed : false;
    s.fixed_position_rad[i] = health ? (*health)[i].fixed_position_rad : 0.0;
  }
  s.r = to_array<kAxes>(lineage.r);
  s.v = to_array<kAxes>(lineage.v);
  s.u = to_array<kSurfaces>(lineage.u);
  return s;
}

SurfaceHealth health_of(const bus::SurfaceState& s, int i) {
  SurfaceHealth h;
  h.effectiveness = s.effectiveness[at(i)];
  h.position_fixed = s.position_fixed[at(i)];
  h.fixed_position_rad = s.fixed_position_rad[at(i)];
  return h;
}

bus::SurfaceDiagnosis diagnosis_sample(std::int64_t step, double t_s,
                                       const std::array<SurfaceDiagnosis, kSurfaces>& surfaces, int allocator_action) {
  bus::SurfaceDiagnosis m;
  m.step = step;
  m.sim_time_s = t_s;
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    const SurfaceDiagnosis& x = surfaces[i];
    m.condition[i] = static_cast<std::uint32_t>(x.condition);
    m.confidence[i] = x.confidence;
    m.detected_step[i] = x.detected_step;
    m.position_rad[i] = x.position_rad;
    m.residual_rad[i] = x.residual_rad;
    m.stuck_position_rad[i] = x.stuck_position_rad;
    m.effectiveness[i] = x.effectiveness;
    m.rate_fraction[i] = x.rate_fraction;
    m.parked[i] = x.parked;
  }
  m.allocator_action = allocator_action;
  return m;
}

std::array<SurfaceDiagnosis, kSurfaces> diagnoses_of(const bus::SurfaceDiagnosis& s) {
  std::array<SurfaceDiagnosis, kSurfaces> d{};
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    SurfaceDiagnosis& x = d[i];
    x.condition = static_cast<SurfaceCondition>(s.condition[i]);
    x.confidence = s.confidence[i];
    x.detected_step = s.detected_step[i];
    x.position_rad = s.position_rad[i];
    x.residual_rad = s.residual_rad[i];
    x.stuck_position_rad = s.stuck_position_rad[i];
    x.effectiveness = s.effectiveness[i];
    x.rate_fraction = s.rate_fraction[i];
    x.parked = s.parked[i];
  }
  return d;
}

// The IDL's FaultType is the core's shifted by FAULT_NONE.
bus::FaultType fault_type_msg(const std::optional<FaultType>& t) {
  return t ? static_cast<bus::FaultType>(static_cast<int>(*t) + 1) : bus::FaultType::FAULT_NONE;
}

std::optional<FaultType> fault_type_of(bus::FaultType t) {
  const int i = static_cast<int>(t);
  if (i < 1 || i >= bus::kFaultTypeCount) return std::nullopt;
  return static_cast<FaultType>(i - 1);
}

const char* fault_type_msg_name(bus::FaultType t) {
  if (t == bus::FaultType::FAULT_NONE) return "none";
  const std::optional<FaultType> f = fault_type_of(t);
  return f ? fault_type_name(*f) : "unknown";
}

FaultRequest fault_request_of(const bus::FaultCommand& c) {
  FaultRequest r;
  r.surface_name = c.surface;
  r.command_id = c.command_id;
  for (double x : {c.activation_time_s, c.duration_s, c.stuck_angle_rad, c.factor, c.bias_rad, c.growth_rad,
                   c.oscillation_amplitude_rad, c.oscillation_frequency_hz}) {
    r.non_finite = r.non_finite || !std::isfinite(x);
  }
  r.surface = surface_index(c.surface);
  if (r.surface < 0) {
    r.error = "unknown surface '" + c.surface + "'";
    return r;
  }
  const int t = static_cast<int>(c.type);
  if (t < 0 || t >= bus::kFaultTypeCount) {
    r.error = "unknown fault type " + std::to_string(t);
    return r;
  }
  r.clear = c.type == bus::FaultType::FAULT_NONE;
  FaultSpec& f = r.spec;
  if (!r.clear) f.type = *fault_type_of(c.type);
  f.id = std::to_string(c.command_id);
  f.activation_s = c.activation_time_s;
  f.duration_s = c.duration_s;
  if (c.stuck_at_given_angle) f.angle_rad = c.stuck_angle_rad;
  const int d = static_cast<int>(c.hardover_direction);
  if (d < 0 || d >= bus::kHardoverDirectionCount) {
    r.error = "unknown hard-over direction " + std::to_string(d);
    return r;
  }
  f.hardover = static_cast<HardoverDirection>(d);
  f.factor = c.factor;
  f.bias_rad = c.bias_rad;
  f.growth_rad = c.growth_rad;
  const int m = static_cast<int>(c.oscillation_mode);
  if (m < 0 || m >= bus::kOscillationModeCount) {
    r.error = "unknown oscillation mode " + std::to_string(m);
    return r;
  }
  f.oscillation = static_cast<OscillationMode>(m);
  f.amplitude_rad = c.oscillation_amplitude_rad;
  f.frequency_hz = c.oscillation_frequency_hz;
  return r;
}

bus::FaultCommand fault_command_sample(const std::string& surface, std::uint64_t command_id, bool clear,
                                       const FaultSpec& f) {
  bus::FaultCommand c;
  c.surface = surface;
  c.command_id = command_id;
  c.type = clear ? bus::FaultType::FAULT_NONE : fault_type_msg(f.type);
  c.activation_time_s = f.activation_s;
  c.duration_s = f.duration_s;
  c.stuck_at_given_angle = f.angle_rad.has_value();
  c.stuck_angle_rad = f.angle_rad.value_or(0.0);
  c.hardover_direction = static_cast<bus::HardoverDirection>(static_cast<int>(f.hardover));
  c.factor = f.factor;
  c.bias_rad = f.bias_rad;
  c.growth_rad = f.growth_rad;
  c.oscillation_mode = static_cast<bus::OscillationMode>(static_cast<int>(f.oscillation));
  c.oscillation_amplitude_rad = f.amplitude_rad;
  c.oscillation_frequency_hz = f.frequency_hz;
  return c;
}

bus::ServiceState state_msg(ServiceState s) { return static_cast<bus::ServiceState>(static_cast<int>(s)); }
ServiceState state_of(bus::ServiceState s) { return static_cast<ServiceState>(static_cast<int>(s)); }

std::uint64_t rejected_total(const bus::ServiceStatus& s) {
  return s.rejected_non_finite + s.rejected_out_of_range + s.rejected_stale + s.rejected_duplicate +
         s.rejected_out_of_sequence + s.rejected_malformed + s.rejected_unexpected_writer;
}

PeerStatus peer_status_of(const bus::ServiceStatus& st) {
  PeerStatus p;
  p.state = state_of(st.state);
  p.detail = st.detail;
  p.last_step = st.loop.last_step;
  p.deadline_misses = st.deadline_misses_requested + st.deadline_misses_offered;
  p.final_report = fmt::format(
      "{} final: {}, deadline misses {}, rejected non_finite={} out_of_range={} stale={} duplicate={} "
      "out_of_sequence={} malformed={} unexpected_writer={}, {} outputs, processing mean {:.1f} us max {:.1f} us",
      st.service, state_name(p.state), p.deadline_misses, st.rejected_non_finite, st.rejected_out_of_range,
      st.rejected_stale, st.rejected_duplicate, st.rejected_out_of_sequence, st.rejected_malformed,
      st.rejected_unexpected_writer, st.loop.steps_processed, st.loop.processing_time_mean_us,
      st.loop.processing_time_max_us);
  return p;
}

bus::Event event_sample(const EventRecord& r, std::uint64_t serial) {
  bus::Event e;
  e.serial = serial;
  e.id = static_cast<bus::EventId>(static_cast<int>(r.id));
  e.severity = static_cast<bus::EventSeverity>(static_cast<int>(r.severity));
  e.source = r.source;
  e.step = r.step;
  e.sim_time_s = r.t_s;
  if (r.surface >= 0) e.surface = std::string(kSurfaceNames[at(r.surface)]);
  e.condition = r.condition;
  e.text = r.text;
  return e;
}

namespace {

// What an event's condition names: a loop topic (input events), a service (peer events), else a
// surface condition.
std::optional<Verdict> check_condition(EventId id, const std::string& condition) {
  if (condition.empty()) return std::nullopt;
  switch (id) {
    case EventId::kInputLost:
    case EventId::kInputReturned:
      for (const bus::TopicInfo& t : bus::bus_table())
        if (condition == t.name) return std::nullopt;
      return Verdict{Rejection::kOutOfRange,
                     "condition '" + condition + "' of " + event_name(id) + " is not a topic of the bus table"};
    case EventId::kPeerLost:
    case EventId::kPeerReturned:
      for (std::string_view s : bus::kAllServiceNames)
        if (bus::is_instance_of(condition, s)) return std::nullopt;
      return Verdict{Rejection::kOutOfRange,
                     "condition '" + condition + "' of " + event_name(id) + " is not a service of the run"};
    default:
      if (condition_from_name(condition)) return std::nullopt;
      return Verdict{Rejection::kOutOfRange,
                     "condition '" + condition + "' of " + event_name(id) + " is not a surface condition"};
  }
}

}  // namespace

std::optional<Verdict> check_event(const bus::Event& e) {
  const auto id = static_cast<int>(e.id);
  if (id < 0 || id >= kEventIds)
    return Verdict{Rejection::kOutOfRange, "id " + std::to_string(id) + " is not an event id"};
  if (!e.surface.empty() && surface_index(e.surface) < 0)
    return Verdict{Rejection::kOutOfRange, "surface '" + e.surface + "' is not one of the five"};
  return check_condition(static_cast<EventId>(id), e.condition);
}

EventRecord event_of(const bus::Event& e) {
  EventRecord r;
  r.id = static_cast<EventId>(static_cast<int>(e.id));
  r.severity = static_cast<Severity>(static_cast<int>(e.severity));
  r.source = e.source;
  r.step = e.step;
  r.t_s = e.sim_time_s;
  r.surface = surface_index(e.surface);
  r.condition = e.condition;
  r.text = e.text;
  return r;
}

}  // namespace fcs::node
