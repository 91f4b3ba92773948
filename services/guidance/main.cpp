// fcs-guidance: fcs/aircraft_state (x_k) -> GuidanceNode (ReferenceProfile at t_k) -> fcs/reference (r_k)
#include "fcs/node/guidance.hpp"
#include "fcs/service/service.hpp"
#include "fcs/service/translate.hpp"

namespace fcs::service {
namespace {

class GuidanceService final : public Service {
 public:
  GuidanceService(RunContext ctx, EventQueue& events)
      : Service(name::kGuidance, std::move(ctx), events),
        node_(scenario_, mode_, node_settings(ctx_), *this),
        reference_writer_(publish_loop<msg::Reference>(topic::kReference)) {
    attach(node_);
    node_.publish_reference = [this](const node::ReferenceSample& r) {
      write(reference_writer_, to_msg(r), topic::kReference, r.step);
    };
    subscribe_loop<msg::AircraftState>(topic::kAircraftState, [this](const msg::AircraftState& x, const SampleMeta& m) {
      node_.on_state(sample_of(x), m.received);
    });
  }

 private:
  node::GuidanceNode node_;
  Writer<msg::Reference>& reference_writer_;
};

}  // namespace
}  // namespace fcs::service

int main(int argc, char** argv) {
  using namespace fcs::service;
  const ServiceInfo info{name::kGuidance, "fcs-guidance", "the reference r(t) for each aircraft state (SPEC A10)"};
  return service_main(argc, argv, info, [](RunContext ctx, EventQueue& events) {
    return std::make_unique<GuidanceService>(std::move(ctx), events);
  });
}
