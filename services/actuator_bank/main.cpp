// fcs-actuator-bank: fcs/surface_command (u_k) -> ActuatorBankNode -> fcs/surface_state (gamma_k), fcs/surface_health
//   fcs/fault_command (validated by the node, applied at its activation sim time); realtime: fcs/aircraft_state
//   clocks the fail-safe while commands are missing.
#include "fcs/node/actuator_bank.hpp"
#include "fcs/service/service.hpp"
#include "fcs/service/translate.hpp"

namespace fcs::service {
namespace {

class ActuatorBankService final : public Service {
 public:
  ActuatorBankService(RunContext ctx, EventQueue& events)
      : Service(name::kActuatorBank, std::move(ctx), events),
        node_(scenario_, mode_, node_settings(ctx_), *this),
        surface_writer_(publish_loop<msg::SurfaceState>(topic::kSurfaceState)),
        health_writer_(bus_.writer<msg::SurfaceHealth>(topic::kSurfaceHealth, profile::kSurfaceKeyedWriter, {})) {
    attach(node_);
    node_.publish_state = [this](const node::SurfaceStateSample& g) {
      write(surface_writer_, to_msg(g), topic::kSurfaceState, g.step);
    };
    node_.publish_health = [this](const node::SurfaceHealthReport& h) {
      write(health_writer_, to_msg(h), topic::kSurfaceHealth, h.step);
    };
    subscribe_loop<msg::SurfaceCommand>(
        topic::kSurfaceCommand,
        [this](const msg::SurfaceCommand& u, const SampleMeta& m) { node_.on_command(sample_of(u), m.received); });
    if (mode_ == Mode::kRealtime) {
      subscribe_loop<msg::AircraftState>(
          topic::kAircraftState,
          [this](const msg::AircraftState& x, const SampleMeta& m) { node_.on_state(sample_of(x), m.received); });
    }
    bus_.reader<msg::FaultCommand>(
        topic::kFaultCommand, profile::kSurfaceKeyedReader, {}, Dispatch::kInline,
        [this](const msg::FaultCommand& c, const SampleMeta&) { node_.on_fault_command(sample_of(c)); });
    node_.start();
  }

 private:
  node::ActuatorBankNode node_;
  Writer<msg::SurfaceState>& surface_writer_;
  Writer<msg::SurfaceHealth>& health_writer_;
};

}  // namespace
}  // namespace fcs::service

int main(int argc, char** argv) {
  using namespace fcs::service;
  const ServiceInfo info{name::kActuatorBank, "fcs-actuator-bank",
                         "the five surfaces' actuator chains (SPEC §4): deflections gamma for each command u"};
  return service_main(argc, argv, info, [](RunContext ctx, EventQueue& events) {
    return std::make_unique<ActuatorBankService>(std::move(ctx), events);
  });
}
