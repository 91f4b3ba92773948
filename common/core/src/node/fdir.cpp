#include "fcs/node/fdir.hpp"

#include "fcs/trace.hpp"

#include <fmt/format.h>

namespace fcs::node {

FdirNode::FdirNode(const Scenario& scenario, Mode mode, const NodeSettings& settings, NodeIo& io)
    : LoopNode(std::string(name::kFdir), scenario, mode, settings, io),
      detector_(scenario.aircraft.limits, scenario.actuator, scenario.fdir.detection),
      state_input_(add_input(topic::kSurfaceState)) {
  io_.log(LogLevel::kInfo,
          fmt::format("fdir: preset {} ({}), residual threshold {:.3f} deg over {} steps", scenario.fdir.name,
                      fdir_mode_name(scenario.fdir.mode), scenario.fdir.detection.residual_threshold_rad * kDegPerRad,
                      scenario.fdir.detection.persistence_steps));
}

void FdirNode::on_surface_state(const SurfaceStateSample& s, TimePoint received) {
  if (!admit(state_input_, s.step, s.t_s, received)) return;
  // A step not seen (realtime keeps the newest sample): the models restart where the surfaces are.
  if (last_step_ >= 0 && s.step != last_step_ + 1) detector_.pause();
  const SurfaceDiagnosisSample d = diagnose(s, scenario_.step_s);
  last_step_ = s.step;
  publish_diagnosis(d);
  io_.output(d.step, d.t_s, received);
}

SurfaceDiagnosisSample FdirNode::diagnose(const SurfaceStateSample& s, double dt_s) {
  if (s.failsafe) {
    detector_.pause();  // the fail-safe's own command, not the loop's: judged again once commands resume
  } else {
    const std::array<DiagnosisChange, kSurfaces> changes = detector_.step(s.step, s.lineage.u, s.gamma, dt_s);
    for (int i = 0; i < kSurfaces; ++i) announce(i, changes[static_cast<std::size_t>(i)], s);
  }
  SurfaceDiagnosisSample d;
  d.step = s.step;
  d.t_s = step_time(s.step, scenario_.step_s);
  for (int i = 0; i < kSurfaces; ++i) d.surfaces[static_cast<std::size_t>(i)] = detector_.diagnosis(i);
  return d;
}

void FdirNode::announce(int surface, DiagnosisChange change, const SurfaceStateSample& s) {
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
  if (change == DiagnosisChange::kDetected) detections_.push_back({surface, condition, s.step, {}, {}, {}});
  raise(change == DiagnosisChange::kDetected ? EventId::kFaultDetected : EventId::kFaultReclassified, Severity::kError,
        s.step, surface,
        fmt::format("{} {}{} (residual {:.3f} deg, confidence {:.2f}, step {})", who, condition, estimate,
                    d.residual_rad * kDegPerRad, d.confidence, s.step),
        condition);
}

}  // namespace fcs::node
