// The in-process closed loop (fcs-sim): the same five components the services run, called in the
// lockstep order of SPEC §8: x_k -> r_k -> v_k -> u_k -> gamma_k -> x_{k+1}.
#pragma once

#include "fcs/actuator.hpp"
#include "fcs/allocator.hpp"
#include "fcs/controller.hpp"
#include "fcs/fault.hpp"
#include "fcs/model.hpp"
#include "fcs/reference.hpp"
#include "fcs/scenario.hpp"
#include "fcs/trace.hpp"

#include <memory>

namespace fcs {

// Factories: one place that turns config into components (used by fcs-sim and the services).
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


class ClosedLoop {
 public:
  explicit ClosedLoop(const Scenario& s);
  // Runs step k = current_step(): fills row with t_k, x_k, r_k, v_k, u_k, gamma_k and advances x.
  void step(TraceRow& row, ControllerDiagnostics* diag = nullptr);
  std::int64_t current_step() const { return k_; }
  bool done() const { return k_ >= steps_; }
  const Plant& plant() const { return plant_; }
  Controller& controller() { return *controller_; }
  ActuatorStage& actuators() { return actuators_; }
  AllocationStage& allocation() { return allocation_; }

 private:
  Scenario scenario_;
  Plant plant_;
  ReferenceProfile reference_;
  std::unique_ptr<Controller> controller_;
  AllocationStage allocation_;
  ActuatorStage actuators_;
  std::int64_t k_ = 0;
  std::int64_t steps_ = 0;
};

}  // namespace fcs
