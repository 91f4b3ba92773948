#include "fcs/components.hpp"

#include "fcs/design.hpp"
#include "fcs/trace.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fcs {

std::unique_ptr<Allocator> make_allocator(const Scenario& s) {
  const EffectivenessMatrix Z = s.aircraft.effectiveness();
  switch (s.allocator.kind) {
    case AllocatorKind::kPseudoInverse:
      return std::make_unique<WeightedPseudoInverse>(Z, s.allocator.B_diagonal);
    case AllocatorKind::kRedistributedPseudoInverse:
      return std::make_unique<RedistributedPseudoInverse>(Z, s.allocator.B_diagonal);
    case AllocatorKind::kWls:
      return std::make_unique<WlsAllocator>(Z, s.allocator.wls);
  }
  throw std::invalid_argument("unknown allocator kind");
}

AllocationStage make_allocation_stage(const Scenario& s) {
  return AllocationStage(make_allocator(s), s.aircraft.limits, s.allocator.reconfigures());
}

std::unique_ptr<Controller> make_controller(const Scenario& s) {
  ControllerDesign design = design_controller(s.aircraft, design_parameters(s));
  switch (s.controller.kind) {
    case ControllerKind::kAdaptiveNn:
      return std::make_unique<AdaptiveNnController>(std::move(design), s.controller.adaptive);
    case ControllerKind::kBaseline:
      return std::make_unique<BaselineController>(std::move(design));
  }
  throw std::invalid_argument("unknown controller kind");
}

ActuatorBank make_actuator_bank(const Scenario& s) { return ActuatorBank(s.aircraft.limits, s.actuator); }

ActuatorStage make_actuator_stage(const Scenario& s) {
  ActuatorStage stage(make_actuator_bank(s));
  for (const ScheduledFault& f : s.faults) stage.schedule_fault(f.surface, f.spec);
  return stage;
}

SurfaceAllocationHealth allocation_health(const SurfaceHealth& h, double actuator_slope) {
  SurfaceAllocationHealth a;
  a.effectiveness = h.effectiveness;
  a.position_fixed = h.position_fixed;
  a.fixed_position_rad = h.fixed_position_rad / actuator_slope;
  return a;
}

std::vector<InjectedFault> injected_faults(const Scenario& s) {
  // The first step k whose t_k = k dt reaches t (a fault acts from the step whose time reaches its activation).
  const auto first_step_at = [&](double t_s) {
    auto k = static_cast<std::int64_t>(std::floor(t_s / s.step_s));
    while (step_time(k, s.step_s) < t_s) ++k;
    while (k > 0 && step_time(k - 1, s.step_s) >= t_s) --k;
    return k;
  };
  std::vector<InjectedFault> out;
  for (const ScheduledFault& f : s.faults) {
    InjectedFault i;
    i.surface = f.surface;
    i.type = fault_type_name(f.spec.type);
    i.onset_step = first_step_at(f.spec.activation_s);
    if (f.spec.duration_s > 0.0) i.end_step = first_step_at(f.spec.activation_s + f.spec.duration_s);
    out.push_back(i);
  }
  return out;
}

FdirMetrics run_fdir_metrics(const Scenario& s, const std::vector<FdirDetectionRecord>& detections,
                             const std::vector<InjectedFault>& reported) {
  std::vector<InjectedFault> injected = injected_faults(s);
  const std::size_t scheduled = injected.size();
  for (const InjectedFault& f : reported) {
    const bool known = std::any_of(injected.begin(), injected.begin() + static_cast<std::ptrdiff_t>(scheduled),
                                   [&](const InjectedFault& x) { return x.surface == f.surface && x.type == f.type; });
    if (!known) injected.push_back(f);
  }
  return fdir_metrics(detections, injected, s.step_s, s.fdir.detection.persistence_steps);
}

}  // namespace fcs
