// fcs-guidance: fcs/aircraft_state (x_k) -> GuidanceNode (ReferenceProfile at t_k) -> fcs/reference (r_k)
#include "fcs/node/guidance.hpp"
#include "fcs/service/service.hpp"

int main(int argc, char** argv) {
  using namespace fcs::service;
  const ServiceInfo info{name::kGuidance, "fcs-guidance", "the reference r(t) for each aircraft state (SPEC A10)"};
  return service_main(argc, argv, info, [](RunContext ctx, EventQueue& events) {
    return std::make_unique<NodeService<fcs::node::GuidanceNode>>(name::kGuidance, std::move(ctx), events);
  });
}
