// fcs-allocator: fcs/virtual_command (v_k) -> AllocationStage::allocate -> fcs/surface_command (u_k)
//   reconfiguration (scenario allocator.reconfiguration): the surfaces' health travels on fcs/surface_state;
//   lockstep allocates step k+1 only with the health after actuator step k (as fcs-sim does), realtime
//   uses the latest.
#include "fcs/closed_loop.hpp"
#include "fcs/service/service.hpp"
#include "fcs/service/translate.hpp"
#include "fcs/trace.hpp"

#include <spdlog/spdlog.h>

#include <optional>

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

  void allocate(const msg::VirtualCommand& v, const SampleMeta& meta) {
    const std::int64_t k = v.step();
    // Lockstep allocates every step with dt, as the in-process loop does; realtime may skip steps,
    // and the rate box then spans every step since the last allocation.
    const double dt_s = mode_ == Mode::kLockstep || last_step_ < 0
                            ? scenario_.step_s
                            : static_cast<double>(k - last_step_) * scenario_.step_s;
    const AllocationResult a = allocation_.allocate(virtual_command_of(v), dt_s);
    const double t_s = step_time(k, scenario_.step_s);
    if (!command_writer_.write(make_surface_command(k, t_s, a))) {
      spdlog::warn("allocator: writing surface command of step {} failed", k);
    }
    last_step_ = k;
    record_output(k, t_s, meta.received);
  }

  AllocationStage allocation_;
  StepGate command_gate_;
  StepGate state_gate_;
  Writer<msg::SurfaceCommand>& command_writer_;
  std::int64_t last_step_ = -1;
  std::int64_t health_step_ = -1;  // step of the surface state whose health is in force
  std::optional<std::pair<msg::VirtualCommand, SampleMeta>> pending_;  // lockstep: waiting for that health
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
