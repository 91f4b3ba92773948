// fcs-allocator: fcs/virtual_command (v_k) -> AllocationStage::allocate -> fcs/surface_command (u_k)
//   reconfiguration (scenario allocator.reconfiguration): the surfaces' health travels on fcs/surface_state;
//   lockstep allocates step k+1 only with the health after actuator step k (as fcs-sim does), realtime
//   uses the latest.
#include "fcs/closed_loop.hpp"
#include "fcs/service/service.hpp"
#include "fcs/service/translate.hpp"
#include "fcs/trace.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <string_view>

namespace fcs::service {
namespace {

class AllocatorService final : public Service {
 public:
  AllocatorService(RunContext ctx, EventQueue& events)
      : Service(name::kAllocator, std::move(ctx), events),
        allocation_(make_allocation_stage(scenario_)),
        command_gate_(make_gate()),
        state_gate_(make_gate()),
        command_writer_(publish_loop<msg::SurfaceCommand>(topic::kSurfaceCommand)) {
    subscribe_loop<msg::VirtualCommand>(
        topic::kVirtualCommand, command_gate_,
        [this](const msg::VirtualCommand& v, const SampleMeta& meta) { on_virtual_command(v, meta); });
    subscribe_loop<msg::SurfaceState>(topic::kSurfaceState, state_gate_,
                                      [this](const msg::SurfaceState& s, const SampleMeta&) { on_surface_state(s); });
    spdlog::info("allocator: {}, reconfiguration {}", allocation_.allocator().name(),
                 allocation_.reconfiguration() ? "on" : "off");
  }

 private:
  bool waits_for_health() const { return allocation_.reconfiguration() && mode_ == Mode::kLockstep; }

  void on_surface_state(const msg::SurfaceState& s) {
    latest_gamma_ = surface_state_of(s);
    gamma_step_ = s.step();
    gamma_received_ = Clock::now();
    if (!allocation_.reconfiguration()) return;
    for (int i = 0; i < kSurfaces; ++i) {
      allocation_.set_health(i, allocation_health_of(s, i, scenario_.actuator.slope));
    }
    health_step_ = s.step();
    if (pending_ && health_step_ >= pending_->first.step() - 1) {
      auto p = std::move(*pending_);
      pending_.reset();
      allocate(p.first, p.second);
    }
  }

  void on_virtual_command(const msg::VirtualCommand& v, const SampleMeta& meta) {
    // Lockstep: step k needs the health after actuator step k-1, which may arrive after v_k.
    if (waits_for_health() && v.step() > 0 && health_step_ < v.step() - 1) {
      pending_.emplace(v, meta);
      return;
    }
    allocate(v, meta);
  }

  // Realtime resilience (docs/RESILIENCE.md). surface_state missing for surface_state_hold_after_ms
  // (the actuator_bank lost or hung, not a late sample): hold the command that keeps the surfaces
  // where they last reported, so that the surfaces -- frozen where the bank left them -- and a restarted bank,
  // which starts at rest at its first command, meet where they were. virtual_command back after a gap
  // (the controller lost or this allocator hung): the surfaces may have moved without us (the
  // fail-safe), so the rate box restarts from where they are.
  void on_input_back(const char* topic_name, double) override {
    if (std::string_view(topic_name) == topic::kSurfaceState && held_) {
      held_.reset();
      spdlog::info("allocator: fcs/surface_state returned; allocating again");
    }
    if (std::string_view(topic_name) == topic::kVirtualCommand) restart_box_ = true;
  }

  // Realtime: the command to repeat while surface_state is missing long enough (none: allocate):
  // the one that holds every surface exactly where it last reported (command_holding, the inverse of
  // its nonlinearity), which is where a restarted bank then starts (ActuatorChannel::start_at_rest).
  const AllocationResult* held_command(std::int64_t k) {
    if (held_) return &*held_;
    if (!input_lost(topic::kSurfaceState) || !last_sent_ || gamma_step_ < 0) return nullptr;
    const double silent_ms = std::chrono::duration<double, std::milli>(Clock::now() - gamma_received_).count();
    if (silent_ms < config_.surface_state_hold_after_ms) return nullptr;
    held_ = *last_sent_;
    for (int i = 0; i < kSurfaces; ++i) held_->u[i] = command_holding(scenario_.actuator, latest_gamma_[i]);
    spdlog::warn("allocator: fcs/surface_state missing for {:.1f} ms: holding the command that keeps the surfaces where "
                 "they last reported (step {}) from step {} until it returns",
                 silent_ms, gamma_step_, k);
    return &*held_;
  }

  // The rate box of step k starts from the surfaces' latest positions (in command units); its dt
  // spans the steps since that surface state.
  double restart_box_from_surfaces(std::int64_t k) {
    SurfaceVector u;
    for (int i = 0; i < kSurfaces; ++i) u[i] = command_holding(scenario_.actuator, latest_gamma_[i]);
    allocation_.restart_from(u);
    restart_box_ = false;
    spdlog::info("allocator: rate box of step {} restarted from the surfaces' positions of step {}", k, gamma_step_);
    return static_cast<double>(std::max<std::int64_t>(1, k - gamma_step_)) * scenario_.step_s;
  }

  void allocate(const msg::VirtualCommand& v, const SampleMeta& meta) {
    const std::int64_t k = v.step();
    if (mode_ == Mode::kRealtime) {
      if (const AllocationResult* held = held_command(k)) return publish(v, *held, meta);
    }
    // Realtime, joining a running loop (a restart): the box starts from the surfaces' positions once
    // one surface state is known (it comes at the loop rate; before it, the surfaces are taken to be
    // at the initial state, as at a fresh start).
    const bool joining = mode_ == Mode::kRealtime && last_step_ < 0 && k > 0;
    if (mode_ == Mode::kRealtime && gamma_step_ >= 0 && (joining || restart_box_)) {
      const double dt_s = restart_box_from_surfaces(k);
      return publish(v, allocation_.allocate(virtual_command_of(v), dt_s), meta);
    }
    // Lockstep allocates every step with dt, as the in-process loop does; realtime may skip steps,
    // and the rate box then spans every step since the last allocation.
    const double dt_s = mode_ == Mode::kLockstep || last_step_ < 0
                            ? scenario_.step_s
                            : static_cast<double>(k - last_step_) * scenario_.step_s;
    publish(v, allocation_.allocate(virtual_command_of(v), dt_s), meta);
  }

  // The command for virtual command v (step k), with v's lineage.
  void publish(const msg::VirtualCommand& v, const AllocationResult& a, const SampleMeta& meta) {
    const std::int64_t k = v.step();
    const double t_s = step_time(k, scenario_.step_s);
    if (!command_writer_.write(make_surface_command(k, t_s, a, lineage_of(v)))) {
      spdlog::warn("allocator: writing surface command of step {} failed", k);
    }
    last_step_ = k;
    record_output(k, t_s, meta.received);
    if (mode_ == Mode::kRealtime) last_sent_ = a;
  }

  AllocationStage allocation_;
  StepGate command_gate_;
  StepGate state_gate_;
  Writer<msg::SurfaceCommand>& command_writer_;
  std::int64_t last_step_ = -1;
  std::int64_t health_step_ = -1;  // step of the surface state whose health is in force
  std::optional<std::pair<msg::VirtualCommand, SampleMeta>> pending_;  // lockstep: waiting for that health
  // Realtime resilience:
  SurfaceVector latest_gamma_ = SurfaceVector::Zero();  // the surfaces' latest positions (surface_state)
  std::int64_t gamma_step_ = -1;                        // their step (-1: none yet)
  Clock::time_point gamma_received_;                    // when that surface state came
  std::optional<AllocationResult> last_sent_;           // the last command published
  std::optional<AllocationResult> held_;  // surface_state missing: this command is repeated
  bool restart_box_ = false;   // virtual_command back after a gap: the box restarts from the surfaces
};

}  // namespace
}  // namespace fcs::service

int main(int argc, char** argv) {
  using namespace fcs::service;
  const ServiceInfo info{name::kAllocator, "fcs-allocator", "control allocation: surface commands u for each virtual command v"};
  return service_main(argc, argv, info, [](RunContext ctx, EventQueue& events) {
    return std::make_unique<AllocatorService>(std::move(ctx), events);
  });
}
