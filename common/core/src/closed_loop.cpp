#include "fcs/closed_loop.hpp"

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
  return AllocationStage(make_allocator(s), s.aircraft.limits, s.allocator.reconfiguration);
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

ClosedLoop::ClosedLoop(const Scenario& s)
    : scenario_(s),
      plant_(s.aircraft, s.initial_state),
      reference_(s.reference),
      controller_(make_controller(s)),
      allocation_(make_allocation_stage(s)),
      actuators_(make_actuator_stage(s)),
      steps_(s.steps()) {}

void ClosedLoop::step(TraceRow& row, ControllerDiagnostics* diag) {
  const double dt = scenario_.step_s;
  row.step = k_;
  row.t_s = step_time(k_, dt);
  row.x = plant_.state();                                   // plant publishes x_k
  row.r = reference_.evaluate(row.t_s);                     // guidance: r_k
  row.v = controller_->step(row.x, row.r, dt, diag);        // controller: v_k
  row.u = allocation_.allocate(row.v, dt).u;                // allocator: u_k
  row.gamma = actuators_.step(row.u, row.t_s, dt);          // actuator_bank: gamma_k
  plant_.step(row.gamma, row.t_s, dt);                      // plant: x_{k+1}
  if (allocation_.reconfiguration()) {                      // surface_health -> allocator, for step k+1
    for (int i = 0; i < kSurfaces; ++i) allocation_.set_health(i, allocation_health(actuators_.health(i, row.t_s), scenario_.actuator.slope));
  }
  ++k_;
}

}  // namespace fcs
