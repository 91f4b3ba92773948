// The components of a run built from its scenario: one place that turns config into the allocator,
// controller and actuator chain (the nodes, fcs-sim and the benches use it), and the scenario's
// faults as the steps they act on.
#pragma once

#include "fcs/actuator.hpp"
#include "fcs/allocator.hpp"
#include "fcs/controller.hpp"
#include "fcs/fault.hpp"
#include "fcs/fdir.hpp"
#include "fcs/scenario.hpp"

#include <memory>
#include <vector>

namespace fcs {

std::unique_ptr<Allocator> make_allocator(const Scenario& s);
AllocationStage make_allocation_stage(const Scenario& s);
std::unique_ptr<Controller> make_controller(const Scenario& s);
ActuatorBank make_actuator_bank(const Scenario& s);
// The actuator bank with the scenario's faults scheduled.
ActuatorStage make_actuator_stage(const Scenario& s);
// What the allocator needs to know of a surface's health. The allocator works in command units
// (eq. 16: the achieved moment is about Z phi u), so a surface held at gamma counts as a command
// gamma / phi.
SurfaceAllocationHealth allocation_health(const SurfaceHealth& h, double actuator_slope);
// The scenario's faults as the steps they act on (metrics.json `fdir`).
std::vector<InjectedFault> injected_faults(const Scenario& s);
// metrics.json `fdir` of a run: its detections against the scenario's faults and those the actuator
// bank reported that the scenario does not explain (injected with fcs-fault during the run).
FdirMetrics run_fdir_metrics(const Scenario& s, const std::vector<FdirDetectionRecord>& detections,
                             const std::vector<InjectedFault>& reported = {});

}  // namespace fcs
