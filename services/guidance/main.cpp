// fcs-guidance: fcs/aircraft_state (x_k) -> ReferenceProfile::evaluate(t_k) -> fcs/reference (r_k)
#include "fcs/reference.hpp"
#include "fcs/service/service.hpp"
#include "fcs/service/translate.hpp"
#include "fcs/trace.hpp"

#include <spdlog/spdlog.h>

namespace fcs::service {
namespace {

class Guidance final : public Service {
 public:
  Guidance(RunContext ctx, EventQueue& events)
      : Service(name::kGuidance, std::move(ctx), events),
        reference_(scenario_.reference),
        state_gate_(make_gate()),
        reference_writer_(publish_loop<msg::Reference>(topic::kReference)) {
    subscribe_loop<msg::AircraftState>(topic::kAircraftState, state_gate_,
                                       [this](const msg::AircraftState& x, const SampleMeta& meta) { on_state(x, meta); });
  }

 private:
  void on_state(const msg::AircraftState& x, const SampleMeta& meta) {
    const double t_s = step_time(x.step(), scenario_.step_s);
    const AxisVector r = reference_.evaluate(t_s);
    if (!reference_writer_.write(make_reference(x.step(), t_s, r))) {
      spdlog::warn("guidance: writing reference of step {} failed", x.step());
    }
    record_output(x.step(), t_s, meta.received);
  }

  ReferenceProfile reference_;
  StepGate state_gate_;
  Writer<msg::Reference>& reference_writer_;
};

}  // namespace
}  // namespace fcs::service

int main(int argc, char** argv) {
  using namespace fcs::service;
  const ServiceInfo info{name::kGuidance, "fcs-guidance", "the reference r(t) for each aircraft state (SPEC A10)"};
  return service_main(argc, argv, info, [](RunContext ctx, EventQueue& events) {
    return std::make_unique<Guidance>(std::move(ctx), events);
  });
}
