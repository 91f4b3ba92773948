// fcs-allocator: fcs/virtual_command (v_k) -> AllocatorNode (AllocationStage) -> fcs/surface_command (u_k)
//   reconfiguration: truth, from the surfaces' health on fcs/surface_state; detected, from the FDIR's
//   fcs/surface_diagnosis (the node pairs steps in lockstep).
#include "fcs/node/allocator.hpp"
#include "fcs/service/service.hpp"

int main(int argc, char** argv) {
  using namespace fcs::service;
  const ServiceInfo info{name::kAllocator, "fcs-allocator",
                         "control allocation: surface commands u for each virtual command v"};
  return service_main(argc, argv, info, [](RunContext ctx, EventQueue& events) {
    return std::make_unique<NodeService<fcs::node::AllocatorNode>>(name::kAllocator, std::move(ctx), events);
  });
}
