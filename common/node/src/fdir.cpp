#include "fcs/node/fdir.hpp"

#include "fcs/trace.hpp"

#include <fmt/format.h>

namespace fcs::node {

FdirNode::FdirNode(const Scenario& scenario, Mode mode, const NodeSettings& settings, NodeIo& io)
    : LoopNode(std::string(name::kFdir), scenario, mode, settings, io),
      detector_(scenario.aircraft.limits, scenario.actuator, scenario.fdir.detection),
      watches_(scenario.fdir.watches, scenario.fdir.actions, scenario.step_s),
      state_input_(add_input(topic::kSurfaceState)),
      parameters_(enable_parameters()) {
  ports_.input<bus::SurfaceState>(topic::kSurfaceState,
                                  [this](const bus::SurfaceState& s, TimePoint t) { on_surface_state(s, t); });
  if (reads_aircraft_state()) {
    aircraft_input_ = &add_input(topic::kAircraftState);
    ports_.input<bus::AircraftState>(topic::kAircraftState,
                                     [this](const bus::AircraftState& x, TimePoint t) { on_aircraft_state(x, t); });
  }
  ports_.output(topic::kSurfaceDiagnosis, publish_diagnosis);
  io_.log(LogLevel::kInfo, fmt::format("fdir: preset {} ({}), residual threshold {:.3f} deg over {} steps, {} watches",
                                       scenario.fdir.name, fdir_mode_name(scenario.fdir.mode),
                                       scenario.fdir.detection.residual_threshold_rad * kDegPerRad,
                                       scenario.fdir.detection.persistence_steps, scenario.fdir.watches.size()));
}

void FdirNode::on_aircraft_state(const bus::AircraftState& x, TimePoint received) {
  if (aircraft_input_ == nullptr || !admit(*aircraft_input_, x.step, x.sim_time_s, received)) return;
  if (mode_ == Mode::kRealtime) {
    latest_state_ = x;
    return;
  }
  states_[x.step] = x;
  if (waiting_ && waiting_->first.step == x.step) {
    auto w = std::move(*waiting_);
    waiting_.reset();
    process(w.first, &states_.at(x.step), w.second);
  }
}

void FdirNode::on_surface_state(const bus::SurfaceState& s, TimePoint received) {
  if (!admit(state_input_, s.step, s.sim_time_s, received)) return;
  if (aircraft_input_ == nullptr) return process(s, nullptr, received);
  if (mode_ == Mode::kRealtime) return process(s, latest_state_ ? &*latest_state_ : nullptr, received);
  const auto x = states_.find(s.step);
  if (x == states_.end()) {
    waiting_.emplace(s, received);  // its aircraft_state is still on the way
    return;
  }
  process(s, &x->second, received);
}

void FdirNode::process(const bus::SurfaceState& s, const bus::AircraftState* state, TimePoint received) {
  // A step not seen (realtime keeps the newest sample): the models restart where the surfaces are.
  if (last_step_ >= 0 && s.step != last_step_ + 1) detector_.pause();
  const bus::SurfaceDiagnosis d = diagnose(s, state, scenario_.step_s);
  last_step_ = s.step;
  states_.erase(states_.begin(), states_.upper_bound(s.step));
  publish_diagnosis(d);
  io_.output(d.step, d.sim_time_s, received);
}

bus::SurfaceDiagnosis FdirNode::diagnose(const bus::SurfaceState& s, const bus::AircraftState* state, double dt_s) {
  if (parameters_.at_boundary(s.step)) {
    detector_.retune(parameters_.tuned().fdir.detection);
    watches_.retune(parameters_.tuned().fdir.watches);
  }
  if (s.failsafe) {
    detector_.pause();  // the fail-safe's own command, not the loop's: judged again once commands resume
  } else {
    const std::array<DiagnosisChange, kSurfaces> changes =
        detector_.step(s.step, to_vector<kSurfaces>(s.u), to_vector<kSurfaces>(s.gamma), dt_s);
    for (int i = 0; i < kSurfaces; ++i) announce(i, changes[static_cast<std::size_t>(i)], s);
  }
  std::array<SurfaceDiagnosis, kSurfaces> surfaces{};
  for (int i = 0; i < kSurfaces; ++i) surfaces[static_cast<std::size_t>(i)] = detector_.diagnosis(i);
  bus::SurfaceDiagnosis d = diagnosis_sample(s.step, step_time(s.step, scenario_.step_s), surfaces, -1);
  run_watches(s, state, surfaces, d);
  return d;
}

// The table reads this step's diagnosis as the detector made it; isolations then override it.
void FdirNode::run_watches(const bus::SurfaceState& s, const bus::AircraftState* state,
                           std::array<SurfaceDiagnosis, kSurfaces>& surfaces, bus::SurfaceDiagnosis& d) {
  for (const WatchOutcome& o : watches_.step(d.step, d.sim_time_s, WatchedStep{state, &s, &d})) {
    const std::string text = watches_.describe(o);
    const FdirAction& a = watches_.action_of(o.watch);
    switch (o.kind) {
      case WatchOutcome::kFired:
        fire(o, s);
        break;
      case WatchOutcome::kSuppressed:
        io_.log(LogLevel::kInfo, fmt::format("fdir: {}: action {} within its cooldown", text, a.name));
        break;
      case WatchOutcome::kCleared:
        raise(EventId::kWatchCleared, Severity::kInfo, s.step, -1, text);
        break;
      case WatchOutcome::kStale:
        raise(EventId::kWatchStale, Severity::kWarning, s.step, -1, text);
        break;
    }
  }
  for (int i = 0; i < kSurfaces; ++i) {
    const auto j = static_cast<std::size_t>(i);
    if (parked_[j]) {
      surfaces[j].parked = true;
      surfaces[j].stuck_position_rad = scenario_.aircraft.limits[j].failsafe_position_rad;
    }
    // The detector's own diagnosis, once it has one, knows more than the watch that isolated it.
    if (!isolated_[j] || surfaces[j].condition != SurfaceCondition::kHealthy) continue;
    SurfaceDiagnosis x = *isolated_[j];
    x.position_rad = surfaces[j].position_rad;
    x.residual_rad = surfaces[j].residual_rad;
    surfaces[j] = x;
  }
  d = diagnosis_sample(d.step, d.sim_time_s, surfaces, allocator_action_);
}

// A watch fired: its action. Those that change what the allocator is told apply in active mode only.
void FdirNode::fire(const WatchOutcome& o, const bus::SurfaceState& s) {
  const FdirAction& a = watches_.action_of(o.watch);
  const std::string text = watches_.describe(o) + ": " + a.name;
  const bool active = scenario_.fdir.mode == FdirMode::kActive;
  const std::string passive = active ? "" : " (passive: not applied)";
  switch (a.type) {
    case FdirActionType::kEvent:
      return raise(EventId::kWatchFired, a.severity, s.step, -1, text);
    case FdirActionType::kReconfigure:
      return isolate(o.watch, o, s);
    case FdirActionType::kPark: {
      const auto j = static_cast<std::size_t>(a.surface);
      if (active) parked_[j] = true;
      return raise(EventId::kWatchFired, a.severity, s.step, a.surface,
                   fmt::format("{} parks {} at its fail-safe position {:.2f} deg{}", text, kSurfaceNames[j],
                               scenario_.aircraft.limits[j].failsafe_position_rad * kDegPerRad, passive));
    }
    case FdirActionType::kSwitchAllocator:
      if (active) allocator_action_ = watches_.watch(o.watch).action;
      return raise(EventId::kWatchFired, a.severity, s.step, -1,
                   fmt::format("{} switches the allocator to {}{}", text, a.allocator->name, passive));
  }
}

// Active mode: the surface is declared in the diagnosis for the rest of the run (stuck where it is,
// or floating) wherever the detector finds it healthy, and that is its detection (fault_detected);
// passive mode, or a surface already diagnosed, only reports the firing.
void FdirNode::isolate(int watch, const WatchOutcome& o, const bus::SurfaceState& s) {
  const FdirAction& a = watches_.action_of(watch);
  const auto j = static_cast<std::size_t>(a.surface);
  const char* condition = condition_name(a.condition);
  const std::string text =
      fmt::format("{}: {} isolates {} as {}", watches_.describe(o), a.name, kSurfaceNames[j], condition);
  if (scenario_.fdir.mode != FdirMode::kActive)
    return raise(EventId::kWatchFired, a.severity, s.step, a.surface, text + " (passive: not applied)", condition);
  if (isolated_[j] || detector_.diagnosis(a.surface).condition != SurfaceCondition::kHealthy)
    return raise(EventId::kWatchFired, a.severity, s.step, a.surface, text + " (already diagnosed)", condition);
  SurfaceDiagnosis d;
  d.condition = a.condition;
  d.confidence = 1.0;
  d.detected_step = s.step;
  d.stuck_position_rad = a.condition == SurfaceCondition::kStuck ? s.gamma[j] : 0.0;
  d.effectiveness = a.condition == SurfaceCondition::kFloating ? 0.0 : 1.0;
  isolated_[j] = d;
  detections_.push_back({a.surface, condition, s.step, {}, {}, {}});
  raise(EventId::kFaultDetected, a.severity, s.step, a.surface, text, condition);
}

void FdirNode::announce(int surface, DiagnosisChange change, const bus::SurfaceState& s) {
  if (change == DiagnosisChange::kNone) return;
  const SurfaceDiagnosis& d = detector_.diagnosis(surface);
  const std::string_view who = kSurfaceNames[static_cast<std::size_t>(surface)];
  const char* condition = condition_name(d.condition);
  if (change == DiagnosisChange::kRecovered) {
    raise(EventId::kFaultRecovered, Severity::kInfo, s.step, surface,
          fmt::format("{} matches its healthy model again (step {})", who, s.step), condition);
    return;
  }
  std::string estimate;
  if (d.condition == SurfaceCondition::kStuck || d.condition == SurfaceCondition::kHardover)
    estimate = fmt::format(" at {:.2f} deg", d.stuck_position_rad * kDegPerRad);
  if (d.condition == SurfaceCondition::kLossOfEffectiveness)
    estimate = fmt::format(", effectiveness {:.2f}", d.effectiveness);
  if (d.condition == SurfaceCondition::kRateDegraded)
    estimate = fmt::format(", {:.0f} % of its rate limit", d.rate_fraction * 100.0);
  // A surface a watch isolated was detected then: the detector's finding reclassifies it.
  const bool detected = change == DiagnosisChange::kDetected && !isolated_[static_cast<std::size_t>(surface)];
  if (detected) detections_.push_back({surface, condition, s.step, {}, {}, {}});
  raise(detected ? EventId::kFaultDetected : EventId::kFaultReclassified, Severity::kError, s.step, surface,
        fmt::format("{} {}{} (residual {:.3f} deg, confidence {:.2f}, step {})", who, condition, estimate,
                    d.residual_rad * kDegPerRad, d.confidence, s.step),
        condition);
}

}  // namespace fcs::node
