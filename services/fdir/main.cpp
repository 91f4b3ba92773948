// fcs-fdir: fcs/surface_state (gamma_k, u_k), and fcs/aircraft_state when the watch table reads it ->
// FdirNode (each surface against its healthy actuator model, then the watches) ->
// fcs/surface_diagnosis, and fcs/event at each detection, recovery and watch firing.
#include "fcs/config/loader.hpp"
#include "fcs/node/fdir.hpp"
#include "fcs/service/service.hpp"
#include "fcs/service/translate.hpp"

namespace fcs::service {
namespace {

class FdirService final : public Service {
 public:
  FdirService(RunContext ctx, EventQueue& events)
      : Service(name::kFdir, std::move(ctx), events),
        node_(scenario_, mode_, node_settings(ctx_), *this),
        diagnosis_writer_(publish_loop<msg::SurfaceDiagnosis>(topic::kSurfaceDiagnosis)) {
    attach(node_);
    node_.publish_diagnosis = [this](const node::SurfaceDiagnosisSample& d) {
      write(diagnosis_writer_, to_msg(d), topic::kSurfaceDiagnosis, d.step);
    };
    subscribe_loop<msg::SurfaceState>(topic::kSurfaceState, [this](const msg::SurfaceState& s, const SampleMeta& m) {
      node_.on_surface_state(sample_of(s), m.received);
    });
    if (node_.reads_aircraft_state()) {
      subscribe_loop<msg::AircraftState>(topic::kAircraftState,
                                         [this](const msg::AircraftState& x, const SampleMeta& m) {
                                           node_.on_aircraft_state(sample_of(x), m.received);
                                         });
    }
  }

 private:
  node::FdirNode node_;
  Writer<msg::SurfaceDiagnosis>& diagnosis_writer_;
};

}  // namespace
}  // namespace fcs::service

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
    return std::make_unique<FdirService>(std::move(ctx), events);
  });
}
