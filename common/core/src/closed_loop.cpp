#include "fcs/closed_loop.hpp"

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

namespace {
node::NodeSettings in_process_settings() { return node::NodeSettings{}; }
}  // namespace

ClosedLoop::ClosedLoop(const Scenario& s)
    : scenario_(s),
      plant_(s.aircraft, s.initial_state),
      guidance_(s, node::Mode::kLockstep, in_process_settings(), io_),
      controller_(std::string(node::name::kController), s, node::Mode::kLockstep, in_process_settings(), io_),
      allocator_(s, node::Mode::kLockstep, in_process_settings(), io_),
      bank_(s, node::Mode::kLockstep, in_process_settings(), io_),
      steps_(s.steps()) {
  if (s.fdir.enabled()) fdir_.emplace(s, node::Mode::kLockstep, in_process_settings(), io_);
}

std::vector<FdirDetectionRecord> ClosedLoop::fdir_detections() const {
  return fdir_ ? fdir_->detections() : std::vector<FdirDetectionRecord>{};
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

FdirMetrics run_fdir_metrics(const Scenario& s, const std::vector<FdirDetectionRecord>& detections) {
  return fdir_metrics(detections, injected_faults(s), s.step_s, s.fdir.detection.persistence_steps);
}

void ClosedLoop::step(TraceRow& row, ControllerDiagnostics* diag) {
  const double dt = scenario_.step_s;
  const node::StateSample x{k_, step_time(k_, dt), plant_.state()};          // plant publishes x_k
  const node::ReferenceSample r = guidance_.reference_for(x);                // guidance: r_k
  const node::VirtualCommandSample v = controller_.command_for(x, r.r, dt);  // controller: v_k
  const node::SurfaceCommandSample u = allocator_.command_for(v, dt);        // allocator: u_k
  node::Lineage lineage = u.lineage;
  lineage.u = u.allocation.u;
  const node::SurfaceStateSample gamma = bank_.state_for(k_, u.allocation.u, dt, lineage, false);  // gamma_k
  plant_.step(gamma.gamma, x.t_s, dt);                                                             // plant: x_{k+1}
  // The health after actuator step k reaches the allocator for step k+1, as on fcs/surface_state (or,
  // reconfiguring from detection, the FDIR's diagnosis of step k, as on fcs/surface_diagnosis).
  const Reconfiguration from = scenario_.allocator.reconfiguration;
  if (fdir_) {
    const node::SurfaceDiagnosisSample d = fdir_->diagnose(gamma, &x, dt);
    if (from == Reconfiguration::kDetected) allocator_.take_diagnosis(d);
  }
  if (from == Reconfiguration::kTruth) allocator_.take_health(gamma);
  row.step = k_;
  row.t_s = x.t_s;
  row.x = x.x;
  row.r = r.r;
  row.v = v.v;
  row.u = u.allocation.u;
  row.gamma = gamma.gamma;
  if (diag != nullptr) *diag = v.diag;
  ++k_;
}

}  // namespace fcs
