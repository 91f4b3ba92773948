// allocator: v_k -> AllocationStage::allocate -> u_k; its preset and weights are run-time
// parameters. With reconfiguration it flies around the faults whose health fcs/surface_state
// carries: lockstep allocates step k+1 only with the health after actuator step k (as the
// in-process loop does), realtime uses the latest. Lockstep reads
// fcs/surface_state only when reconfiguring from the truth (nothing else of it is used there).
// Realtime resilience (docs/RESILIENCE.md): surface_state missing for surface_state_hold_after_ms ->
// hold the command that keeps the surfaces where they last reported; virtual_command back after a
// gap, or joining a running loop -> the rate box restarts from where the surfaces are.
#pragma once

#include "fcs/allocator.hpp"
#include "fcs/node/loop_node.hpp"
#include "fcs/node/samples.hpp"

#include <functional>
#include <optional>

namespace fcs::node {

class AllocatorNode final : public LoopNode {
 public:
  AllocatorNode(const Scenario& scenario, Mode mode, const NodeSettings& settings, NodeIo& io);
  std::function<void(const bus::SurfaceCommand&)> publish_command;

  void on_virtual_command(const bus::VirtualCommand& v, TimePoint received);
  void on_surface_state(const bus::SurfaceState& s, TimePoint received);
  // reconfiguration: detected: the FDIR's diagnosis takes the place of the truth's health.
  void on_surface_diagnosis(const bus::SurfaceDiagnosis& d, TimePoint received);

  // The steps themselves, shared with the in-process loop.
  bus::SurfaceCommand command_for(const bus::VirtualCommand& v, double dt_s);
  void take_health(const bus::SurfaceState& s);
  void take_diagnosis(const bus::SurfaceDiagnosis& d);
  AllocationStage& allocation() { return allocation_; }

 private:
  void on_input_back(const char* topic_name, double gap_ms) override;
  bool waits_for_health() const { return allocation_.reconfiguration() && lockstep(); }
  void health_arrived();
  void respond_to_detection(std::int64_t k);
  void switch_to(const AllocatorConfig& to, std::int64_t k, const std::string& why);
  void follow_allocator_action(const bus::SurfaceDiagnosis& d);
  void allocate(const bus::VirtualCommand& v, TimePoint received);
  const AllocationResult* held_command(std::int64_t k);
  double restart_box_from_surfaces(std::int64_t k);
  void publish(const bus::VirtualCommand& v, const AllocationResult& a, TimePoint received);
  // The run-time changes due at step k: the allocator rebuilt from the tuned scenario (health and rate
  // box kept).
  void begin_step(std::int64_t k);

  AllocationStage allocation_;
  Input& command_input_;
  Input* state_input_ = nullptr;  // realtime, or reconfiguring from the truth
  Tunables& parameters_;
  Input* diagnosis_input_ = nullptr;  // reconfiguration: detected
  bool switched_ = false;             // the FDIR has responded to a detection
  bool switched_allocator_ = false;   // an FDIR response or action switched the preset
  int allocator_action_ = -1;         // the fdir switch_allocator action in force
  std::string allocation_name_;       // the allocator preset in force
  std::int64_t last_step_ = -1;
  std::int64_t health_step_ = -1;  // step of the surface state whose health is in force
  std::optional<std::pair<bus::VirtualCommand, TimePoint>> pending_;  // lockstep: waiting for that health
  SurfaceVector latest_gamma_ = SurfaceVector::Zero();                // the surfaces' latest positions
  std::int64_t gamma_step_ = -1;                                      // their step (-1: none yet)
  TimePoint gamma_received_{};
  std::optional<AllocationResult> last_sent_;
  std::optional<AllocationResult> held_;  // surface_state missing: this command is repeated
  bool restart_box_ = false;              // virtual_command back after a gap
};

}  // namespace fcs::node
