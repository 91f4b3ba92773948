// The in-process closed loop (fcs-sim): the services' nodes, called in the lockstep order of SPEC §8:
// x_k -> r_k -> v_k -> u_k -> gamma_k -> x_{k+1}.
#pragma once

#include "fcs/actuator.hpp"
#include "fcs/allocator.hpp"
#include "fcs/controller.hpp"
#include "fcs/fault.hpp"
#include "fcs/model.hpp"
#include "fcs/node/actuator_bank.hpp"
#include "fcs/node/allocator.hpp"
#include "fcs/node/controller.hpp"
#include "fcs/node/fdir.hpp"
#include "fcs/node/guidance.hpp"
#include "fcs/reference.hpp"
#include "fcs/scenario.hpp"
#include "fcs/trace.hpp"

#include <memory>
#include <optional>
#include <vector>

namespace fcs {

// The in-process loop runs the services' nodes in lockstep, handing each sample straight to the next
// stage: the step code is the services' own, so fcs-sim and the five processes agree by construction.
class ClosedLoop {
 public:
  // settings: the services' (config/services.yaml, fcs/config/node_settings.hpp), as the processes run.
  ClosedLoop(const Scenario& s, const node::NodeSettings& settings);
  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;
  // Runs step k = current_step(): fills row with t_k, x_k, r_k, v_k, u_k, gamma_k and advances x.
  void step(TraceRow& row, ControllerDiagnostics* diag = nullptr);
  std::int64_t current_step() const { return k_; }
  bool done() const { return k_ >= steps_; }
  const Plant& plant() const { return plant_; }
  const Scenario& scenario() const { return scenario_; }
  const node::NodeSettings& settings() const { return settings_; }
  Controller& controller() { return controller_.controller(); }
  ActuatorStage& actuators() { return bank_.stage(); }
  AllocationStage& allocation() { return allocator_.allocation(); }
  // The run's events so far (FDIR detections, the allocator's response), oldest first.
  const std::vector<node::EventRecord>& events() const { return io_.events; }
  // FDIR's detections (empty without FDIR).
  std::vector<FdirDetectionRecord> fdir_detections() const;

 private:
  // The nodes' port in one process: no log, no status, nothing to reject (samples go straight on).
  class InProcessIo final : public node::NodeIo {
   public:
    node::TimePoint now() const override { return {}; }
    void log(node::LogLevel, const std::string&) override {}
    node::ServiceState state() const override { return node::ServiceState::kRunning; }
    void set_state(node::ServiceState, const std::string&) override {}
    void finish(int, const std::string&) override {}
    void reject(const char*, const bus::Verdict&) override {}
    void output(std::int64_t, double, node::TimePoint) override {}
    void event(const node::EventRecord& e) override { events.push_back(e); }
    std::vector<node::EventRecord> events;
  };

  Scenario scenario_;
  node::NodeSettings settings_;
  InProcessIo io_;
  Plant plant_;
  node::GuidanceNode guidance_;
  node::ControllerNode controller_;
  node::AllocatorNode allocator_;
  node::ActuatorBankNode bank_;
  std::optional<node::FdirNode> fdir_;
  std::int64_t k_ = 0;
  std::int64_t steps_ = 0;
};

}  // namespace fcs
