// fcs-fdir: fcs/surface_state (gamma_k, u_k), and fcs/aircraft_state when the watch table reads it ->
// FdirNode (each surface against its healthy actuator model, then the watches) ->
// fcs/surface_diagnosis, and fcs/event at each detection, recovery and watch firing.
#include "fcs/config/loader.hpp"
#include "fcs/node/fdir.hpp"
#include "fcs/service/service.hpp"

int main(int argc, char** argv) {
  using namespace fcs::service;
  const ServiceInfo info{name::kFdir, "fcs-fdir",
                         "fault detection from measurements: each surface's diagnosis from its surface state"};
  return service_main(argc, argv, info, [](RunContext ctx, EventQueue& events) {
    if (!ctx.scenario.fdir.enabled()) {
      throw fcs::config::ConfigError(ctx.options.scenario_path +
                                     ": key 'fdir': the scenario names no fdir preset (or "
                                     "one in disabled mode): this run has no FDIR");
    }
    return std::make_unique<NodeService<fcs::node::FdirNode>>(name::kFdir, std::move(ctx), events);
  });
}
