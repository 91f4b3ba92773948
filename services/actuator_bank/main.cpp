// fcs-actuator-bank: fcs/surface_command (u_k) -> ActuatorBankNode -> fcs/surface_state (gamma_k), fcs/surface_health
//   fcs/fault_command (validated by the node, applied at its activation sim time); realtime: the node's
//   wake-ups clock the fail-safe while commands are missing.
#include "fcs/node/actuator_bank.hpp"
#include "fcs/service/service.hpp"

namespace fcs::service {
namespace {

class ActuatorBankService final : public Service {
 public:
  ActuatorBankService(RunContext ctx, EventQueue& events)
      : Service(name::kActuatorBank, std::move(ctx), events), node_(scenario_, mode_, settings_, *this) {
    attach(node_);
    node_.start();  // every surface's initial health, once the health writer is connected
  }

 private:
  std::optional<Clock::time_point> next_wakeup() const override { return node_.next_wakeup(); }
  void on_wakeup(Clock::time_point now) override { node_.on_wakeup(now); }

  node::ActuatorBankNode node_;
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
