// fcs-allocator: fcs/virtual_command (v_k) -> AllocatorNode (AllocationStage) -> fcs/surface_command (u_k)
//   reconfiguration: truth, from the surfaces' health on fcs/surface_state; detected, from the FDIR's
//   fcs/surface_diagnosis (the node pairs steps in lockstep).
#include "fcs/node/allocator.hpp"
#include "fcs/service/service.hpp"
#include "fcs/service/translate.hpp"

namespace fcs::service {
namespace {

class AllocatorService final : public Service {
 public:
  AllocatorService(RunContext ctx, EventQueue& events)
      : Service(name::kAllocator, std::move(ctx), events),
        node_(scenario_, mode_, node_settings(ctx_), *this),
        command_writer_(publish_loop<msg::SurfaceCommand>(topic::kSurfaceCommand)) {
    attach(node_);
    node_.publish_command = [this](const node::SurfaceCommandSample& u) {
      write(command_writer_, to_msg(u), topic::kSurfaceCommand, u.step);
    };
    subscribe_loop<msg::VirtualCommand>(topic::kVirtualCommand,
                                        [this](const msg::VirtualCommand& v, const SampleMeta& m) {
                                          node_.on_virtual_command(sample_of(v), m.received);
                                        });
    subscribe_loop<msg::SurfaceState>(topic::kSurfaceState, [this](const msg::SurfaceState& s, const SampleMeta& m) {
      node_.on_surface_state(sample_of(s), m.received);
    });
    if (scenario_.allocator.reconfiguration == Reconfiguration::kDetected) {
      subscribe_loop<msg::SurfaceDiagnosis>(topic::kSurfaceDiagnosis,
                                            [this](const msg::SurfaceDiagnosis& d, const SampleMeta& m) {
                                              node_.on_surface_diagnosis(sample_of(d), m.received);
                                            });
    }
  }

 private:
  node::AllocatorNode node_;
  Writer<msg::SurfaceCommand>& command_writer_;
};

}  // namespace
}  // namespace fcs::service

int main(int argc, char** argv) {
  using namespace fcs::service;
  const ServiceInfo info{name::kAllocator, "fcs-allocator",
                         "control allocation: surface commands u for each virtual command v"};
  return service_main(argc, argv, info, [](RunContext ctx, EventQueue& events) {
    return std::make_unique<AllocatorService>(std::move(ctx), events);
  });
}
