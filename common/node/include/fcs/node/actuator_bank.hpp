// actuator_bank: u_k -> ActuatorStage::step -> gamma_k (SPEC §4), with each surface's health.
//   faults: the scenario's, plus fault commands (validated, applied at their activation sim time);
//   every change of a surface's health, and every fault command handled, goes out as a health report.
//   realtime fail-safe: the surface_command deadline missed -> FailsafeMonitor: hold the last command
//   for failsafe_hold_ms, then slew to the fail-safe positions, one step per step_s of its own clock
//   (the node's wake-ups; the loop's steps counted from the last command, never ahead of the plant's).
#pragma once

#include "fcs/failsafe.hpp"
#include "fcs/fault.hpp"
#include "fcs/node/loop_node.hpp"
#include "fcs/node/samples.hpp"

#include <array>
#include <cmath>
#include <functional>
#include <optional>

namespace fcs::node {

class ActuatorBankNode final : public LoopNode {
 public:
  ActuatorBankNode(const Scenario& scenario, Mode mode, const NodeSettings& settings, NodeIo& io);
  std::function<void(const bus::SurfaceState&)> publish_state;
  std::function<void(const bus::SurfaceHealth&)> publish_health;

  // Publishes every surface's initial health (call once the outputs are connected).
  void start();
  void on_command(const bus::SurfaceCommand& u, TimePoint received);
  // Realtime, while the fail-safe is active: when the fail-safe's next step is due (none otherwise).
  std::optional<TimePoint> next_wakeup() const;
  // The fail-safe's clock: one actuator step per loop step while commands are missing.
  void on_wakeup(TimePoint now);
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
  // The loop step at `now` counted from the last command followed, one behind so that a late tick of
  // the plant's never sees a surface state ahead of its aircraft state.
  std::int64_t clock_step(TimePoint now) const;
  Clock::duration step_period() const;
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
  std::int64_t clock_origin_step_ = -1;  // the fail-safe's clock: the last command followed, and when
  TimePoint clock_origin_{};
  std::int64_t clock_step_ = -1;     // the last step the fail-safe's clock handled
  std::int64_t produced_step_ = -1;  // last step answered on surface_state
  std::int64_t actuated_step_ = -1;  // last step the actuator chain was stepped for
  double produced_t_s_ = 0.0;
};

}  // namespace fcs::node
