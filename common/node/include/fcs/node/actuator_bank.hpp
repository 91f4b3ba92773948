// actuator_bank: u_k -> ActuatorStage::step -> gamma_k (SPEC §4), with each surface's health.
//   faults: the scenario's, plus fault commands (validated, applied at their activation sim time);
//   every change of a surface's health, and every fault command handled, goes out as a health report.
//   realtime fail-safe: the surface_command deadline missed -> FailsafeMonitor: hold the last command
//   for failsafe_hold_ms, then slew to the fail-safe positions, clocked by the aircraft states.
#pragma once

#include "fcs/failsafe.hpp"
#include "fcs/fault.hpp"
#include "fcs/node/loop_node.hpp"
#include "fcs/node/samples.hpp"

#include <array>
#include <cmath>
#include <functional>

namespace fcs::node {

class ActuatorBankNode final : public LoopNode {
 public:
  ActuatorBankNode(const Scenario& scenario, Mode mode, const NodeSettings& settings, NodeIo& io);
  std::function<void(const bus::SurfaceState&)> publish_state;
  std::function<void(const bus::SurfaceHealth&)> publish_health;

  // Publishes every surface's initial health (call once the outputs are connected).
  void start();
  void on_command(const bus::SurfaceCommand& u, TimePoint received);
  // Realtime: the fail-safe's clock (one actuator step per aircraft state while commands are missing).
  void on_state(const bus::AircraftState& x, TimePoint received);
  // A fault command; `invalid`: the transport's value check refused it (it is refused, and says why).
  void on_fault_command(const bus::FaultCommand& c, const std::optional<Verdict>& invalid = std::nullopt);

  // The step itself, shared with the in-process loop: gamma_k with the health after it.
  bus::SurfaceState state_for(std::int64_t k, const SurfaceVector& u, double dt_s, const Lineage& lineage,
                              bool failsafe);
  ActuatorStage& stage() { return stage_; }
  const FailsafeMonitor& failsafe() const { return failsafe_; }

 private:
  void on_input_lost(const char* topic_name) override;
  void on_command_deadline_missed();
  void join_at(std::int64_t k, const SurfaceVector& u);
  void report_resumed(std::int64_t k);
  void report_phase(FailsafePhase phase, std::int64_t k);
  void refuse_fault_command(const FaultRequest& c, const std::string& reason);
  void emit(std::int64_t k, const SurfaceVector& u, double dt_s, bool failsafe, TimePoint received);
  void update_health(double t_s);
  void publish_all_health(const std::string& detail);
  void publish_surface_health(int i, const std::string& detail);
  double now_s() const { return seconds_of(io_.now()); }
  ActuatorBank& bank() { return stage_.bank(); }

  ActuatorStage stage_;
  std::array<SurfaceHealth, kSurfaces> health_{};
  std::array<std::uint64_t, kSurfaces> last_command_{};
  std::array<bool, kSurfaces> refused_{};
  Lineage lineage_;  // of the surface state being produced: the last command's r, v and the u followed
  FailsafeMonitor failsafe_;
  Input& command_input_;
  Input* state_input_ = nullptr;     // realtime only
  std::int64_t produced_step_ = -1;  // last step answered on surface_state
  std::int64_t actuated_step_ = -1;  // last step the actuator chain was stepped for
  double produced_t_s_ = 0.0;
};

}  // namespace fcs::node
