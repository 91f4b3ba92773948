#include "fcs/node/allocator.hpp"

#include "fcs/actuator.hpp"
#include "fcs/components.hpp"
#include "fcs/trace.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string_view>

namespace fcs::node {

AllocatorNode::AllocatorNode(const Scenario& scenario, Mode mode, const NodeSettings& settings, NodeIo& io)
    : LoopNode(std::string(name::kAllocator), scenario, mode, settings, io),
      allocation_(make_allocation_stage(scenario)),
      command_input_(add_input(topic::kVirtualCommand)),
      parameters_(enable_parameters()),
      allocation_name_(scenario.allocator.name) {
  // Once the FDIR's response has switched the preset, the scenario's allocator is no longer the one flying.
  parameters_.veto = [this](const std::string& key) -> std::string {
    if (!switched_allocator_) return "";
    return key + ": the FDIR's response allocator " + allocation_name_ +
           " is in force; run-time changes tune the scenario's allocator only";
  };
  ports_.input<bus::VirtualCommand>(topic::kVirtualCommand,
                                    [this](const bus::VirtualCommand& v, TimePoint t) { on_virtual_command(v, t); });
  // Lockstep needs the surface states only for the truth's health; realtime also for where the surfaces are.
  if (!lockstep() || scenario.allocator.reconfiguration == Reconfiguration::kTruth) {
    state_input_ = &add_input(topic::kSurfaceState);
    ports_.input<bus::SurfaceState>(topic::kSurfaceState,
                                    [this](const bus::SurfaceState& s, TimePoint t) { on_surface_state(s, t); });
  }
  if (scenario.allocator.reconfiguration == Reconfiguration::kDetected) {
    diagnosis_input_ = &add_input(topic::kSurfaceDiagnosis);
    ports_.input<bus::SurfaceDiagnosis>(
        topic::kSurfaceDiagnosis, [this](const bus::SurfaceDiagnosis& d, TimePoint t) { on_surface_diagnosis(d, t); });
  }
  ports_.output(topic::kSurfaceCommand, publish_command);
  io_.log(LogLevel::kInfo, fmt::format("allocator: {}, reconfiguration {}", allocation_.allocator().name(),
                                       reconfiguration_name(scenario.allocator.reconfiguration)));
}

void AllocatorNode::begin_step(std::int64_t k) {
  if (!parameters_.at_boundary(k)) return;
  allocation_.replace_allocator(make_allocator(parameters_.tuned()));
  allocation_name_ = parameters_.tuned().allocator.name;
}

bus::SurfaceCommand AllocatorNode::command_for(const bus::VirtualCommand& v, double dt_s) {
  begin_step(v.step);
  const AllocationResult a = allocation_.allocate(to_vector<kAxes>(v.v), dt_s);
  return surface_command_sample(v.step, step_time(v.step, scenario_.step_s), a, lineage_of(v));
}

void AllocatorNode::take_health(const bus::SurfaceState& s) {
  for (int i = 0; i < kSurfaces; ++i)
    allocation_.set_health(i, allocation_health(health_of(s, i), scenario_.actuator.slope));
  health_step_ = s.step;
}

void AllocatorNode::take_diagnosis(const bus::SurfaceDiagnosis& d) {
  bool detected = false;
  const std::array<SurfaceDiagnosis, kSurfaces> surfaces = diagnoses_of(d);
  for (int i = 0; i < kSurfaces; ++i) {
    const SurfaceDiagnosis& s = surfaces[static_cast<std::size_t>(i)];
    allocation_.set_health(i, allocation_health(s, scenario_.actuator.slope));
    detected = detected || s.condition != SurfaceCondition::kHealthy;
  }
  health_step_ = d.step;
  if (detected && !switched_) respond_to_detection(d.step);
  if (d.allocator_action != allocator_action_) follow_allocator_action(d);
}

// A switch_allocator action of the fdir preset fired: its preset from the next step on. The index
// names an action of the scenario's own preset; any other is refused (counted, logged).
void AllocatorNode::follow_allocator_action(const bus::SurfaceDiagnosis& d) {
  const auto& actions = scenario_.fdir.actions;
  const int i = d.allocator_action;
  if (i < 0 || i >= static_cast<int>(actions.size()) ||
      actions[static_cast<std::size_t>(i)].type != FdirActionType::kSwitchAllocator) {
    io_.reject(topic::kSurfaceDiagnosis,
               Verdict{Rejection::kOutOfRange, fmt::format("allocator_action {} at step {} is not a switch_allocator "
                                                           "action of fdir preset {}",
                                                           i, d.step, scenario_.fdir.name)});
    return;
  }
  allocator_action_ = i;
  const FdirAction& a = actions[static_cast<std::size_t>(i)];
  switch_to(*a.allocator, d.step, fmt::format("fdir action {} at step {}", a.name, d.step));
}

// The FDIR's table may switch the allocator preset once a fault is known (the rate box carries on).
void AllocatorNode::respond_to_detection(std::int64_t k) {
  switched_ = true;
  const std::optional<AllocatorConfig>& to = scenario_.fdir.response_allocator;
  if (!to || scenario_.fdir.mode != FdirMode::kActive) return;
  switch_to(*to, k, fmt::format("fault detected at step {}", k));
}

void AllocatorNode::switch_to(const AllocatorConfig& to, std::int64_t k, const std::string& why) {
  Scenario s = scenario_;
  s.allocator = to;
  allocation_.replace_allocator(make_allocator(s));
  switched_allocator_ = true;
  raise(EventId::kAllocatorSwitched, Severity::kWarning, k, -1,
        fmt::format("allocator switched from {} to {} from step {} on ({})", allocation_name_, to.name, k + 1, why));
  allocation_name_ = to.name;
}

void AllocatorNode::health_arrived() {
  if (pending_ && health_step_ >= pending_->first.step - 1) {
    auto p = std::move(*pending_);
    pending_.reset();
    allocate(p.first, p.second);
  }
}

void AllocatorNode::on_surface_diagnosis(const bus::SurfaceDiagnosis& d, TimePoint received) {
  if (diagnosis_input_ == nullptr || !admit(*diagnosis_input_, d.step, d.sim_time_s, received)) return;
  take_diagnosis(d);
  health_arrived();
}

void AllocatorNode::on_surface_state(const bus::SurfaceState& s, TimePoint received) {
  if (state_input_ == nullptr || !admit(*state_input_, s.step, s.sim_time_s, received)) return;
  latest_gamma_ = to_vector<kSurfaces>(s.gamma);
  gamma_step_ = s.step;
  gamma_received_ = received;
  if (scenario_.allocator.reconfiguration != Reconfiguration::kTruth) return;
  take_health(s);
  health_arrived();
}

void AllocatorNode::on_virtual_command(const bus::VirtualCommand& v, TimePoint received) {
  if (!admit(command_input_, v.step, v.sim_time_s, received)) return;
  // Lockstep: step k needs the health after actuator step k-1, which may arrive after v_k.
  if (waits_for_health() && v.step > 0 && health_step_ < v.step - 1) {
    pending_.emplace(v, received);
    return;
  }
  allocate(v, received);
}

void AllocatorNode::on_input_back(const char* topic_name, double /*gap_ms*/) {
  if (std::string_view(topic_name) == topic::kSurfaceState && held_) {
    held_.reset();
    io_.log(LogLevel::kInfo, "allocator: fcs/surface_state returned; allocating again");
  }
  if (std::string_view(topic_name) == topic::kVirtualCommand) restart_box_ = true;
}

// The command that holds every surface exactly where it last reported (command_holding, the inverse
// of its nonlinearity), which is where a restarted bank starts (ActuatorChannel::start_at_rest).
const AllocationResult* AllocatorNode::held_command(std::int64_t k) {
  if (held_) return &*held_;
  if (!input_lost(topic::kSurfaceState) || !last_sent_ || gamma_step_ < 0) return nullptr;
  const double silent_ms = milliseconds_between(gamma_received_, io_.now());
  if (silent_ms < settings_.surface_state_hold_after_ms) return nullptr;
  held_ = *last_sent_;
  for (int i = 0; i < kSurfaces; ++i) held_->u[i] = command_holding(scenario_.actuator, latest_gamma_[i]);
  io_.log(LogLevel::kWarn,
          fmt::format("allocator: fcs/surface_state missing for {:.1f} ms: holding the command that keeps the "
                      "surfaces where they last reported (step {}) from step {} until it returns",
                      silent_ms, gamma_step_, k));
  return &*held_;
}

// The rate box of step k starts from the surfaces' latest positions (in command units); its dt spans
// the steps since that surface state.
double AllocatorNode::restart_box_from_surfaces(std::int64_t k) {
  SurfaceVector u;
  for (int i = 0; i < kSurfaces; ++i) u[i] = command_holding(scenario_.actuator, latest_gamma_[i]);
  allocation_.restart_from(u);
  restart_box_ = false;
  io_.log(
      LogLevel::kInfo,
      fmt::format("allocator: rate box of step {} restarted from the surfaces' positions of step {}", k, gamma_step_));
  return static_cast<double>(std::max<std::int64_t>(1, k - gamma_step_)) * scenario_.step_s;
}

void AllocatorNode::allocate(const bus::VirtualCommand& v, TimePoint received) {
  const std::int64_t k = v.step;
  begin_step(k);
  const AxisVector vk = to_vector<kAxes>(v.v);
  if (!lockstep()) {
    if (const AllocationResult* held = held_command(k)) return publish(v, *held, received);
    // Joining a running loop (a restart): the box starts from the surfaces' positions once one
    // surface state is known (before it, the surfaces are taken to be at the initial state).
    const bool joining = last_step_ < 0 && k > 0;
    if (gamma_step_ >= 0 && (joining || restart_box_)) {
      const double dt_s = restart_box_from_surfaces(k);
      return publish(v, allocation_.allocate(vk, dt_s), received);
    }
  }
  publish(v, allocation_.allocate(vk, span_dt(k, last_step_)), received);
}

void AllocatorNode::publish(const bus::VirtualCommand& v, const AllocationResult& a, TimePoint received) {
  const bus::SurfaceCommand c = surface_command_sample(v.step, step_time(v.step, scenario_.step_s), a, lineage_of(v));
  publish_command(c);
  last_step_ = v.step;
  io_.output(c.step, c.sim_time_s, received);
  if (!lockstep()) last_sent_ = a;
}

}  // namespace fcs::node
