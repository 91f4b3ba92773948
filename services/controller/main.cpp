// fcs-controller: fcs/aircraft_state (x_k) + fcs/reference (r_k) -> ControllerNode (eq. 28-31) -> fcs/virtual_command
// (v_k)
//   --standby (realtime only): the hot standby, controller_standby: the same node on the same samples,
//   publishing at a lower EXCLUSIVE ownership strength (config/services.yaml controller.*), so readers
//   take its commands only once the primary misses their deadline or its liveliness lapses.
#include "fcs/node/controller.hpp"
#include "fcs/service/service.hpp"

#include <spdlog/spdlog.h>

namespace fcs::service {
namespace {

class ControllerService final : public Service {
 public:
  ControllerService(RunContext ctx, EventQueue& events, bool standby)
      : Service(standby ? name::kControllerStandby : name::kController, std::move(ctx), events),
        node_(name_, scenario_, mode_, settings_, *this) {
    attach(node_);
    const ControllerDesign& d = node_.controller().design();
    spdlog::info(
        "{}: {} (k1 {}, Riccati relative residual {:.3g}, rcond {:.3g}); fcs/virtual_command ownership "
        "strength {}",
        name_, node_.controller().name(), d.k1, d.riccati_relative_residual, d.riccati_rcond,
        standby ? config_.controller.ownership_strength_standby : config_.controller.ownership_strength_primary);
  }

 private:
  void on_peer_silent(const std::string& service) override {
    node_.on_twin_silent(service);
    Service::on_peer_silent(service);
  }

  node::ControllerNode node_;
};

}  // namespace
}  // namespace fcs::service

int main(int argc, char** argv) {
  using namespace fcs::service;
  const ServiceInfo info{name::kController, "fcs-controller",
                         "the virtual command v for each aircraft state and reference (eq. 28-31)", false, true};
  return service_main(argc, argv, info, [](RunContext ctx, EventQueue& events) {
    const bool standby = ctx.options.standby;
    return std::make_unique<ControllerService>(std::move(ctx), events, standby);
  });
}
