// fcs-allocator: fcs/virtual_command (v_k) -> AllocationStage::allocate -> fcs/surface_command (u_k)
#include "fcs/closed_loop.hpp"
#include "fcs/service/service.hpp"
#include "fcs/service/translate.hpp"
#include "fcs/trace.hpp"

#include <spdlog/spdlog.h>

namespace fcs::service {
namespace {

class AllocatorService final : public Service {
 public:
  AllocatorService(RunContext ctx, EventQueue& events)
      : Service(name::kAllocator, std::move(ctx), events),
        allocation_(make_allocation_stage(scenario_)),
        command_gate_(make_gate()),
        command_writer_(publish_loop<msg::SurfaceCommand>(topic::kSurfaceCommand)) {
    subscribe_loop<msg::VirtualCommand>(
        topic::kVirtualCommand, command_gate_,
        [this](const msg::VirtualCommand& v, const SampleMeta& meta) { on_virtual_command(v, meta); });
    spdlog::info("allocator: {}", allocation_.allocator().name());
  }

 private:
  void on_virtual_command(const msg::VirtualCommand& v, const SampleMeta& meta) {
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
  Writer<msg::SurfaceCommand>& command_writer_;
  std::int64_t last_step_ = -1;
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
