#include "fcs/loop/closed_loop.hpp"

namespace fcs {

ClosedLoop::ClosedLoop(const Scenario& s, const node::NodeSettings& settings)
    : scenario_(s),
      settings_(settings),
      plant_(s.aircraft, s.initial_state),
      guidance_(s, bus::Mode::kLockstep, settings_, io_),
      controller_(std::string(bus::name::kController), s, bus::Mode::kLockstep, settings_, io_),
      allocator_(s, bus::Mode::kLockstep, settings_, io_),
      bank_(s, bus::Mode::kLockstep, settings_, io_),
      steps_(s.steps()) {
  if (s.fdir.enabled()) fdir_.emplace(s, bus::Mode::kLockstep, settings_, io_);
}

std::vector<FdirDetectionRecord> ClosedLoop::fdir_detections() const {
  return fdir_ ? fdir_->detections() : std::vector<FdirDetectionRecord>{};
}

void ClosedLoop::step(TraceRow& row, ControllerDiagnostics* diag) {
  const double dt = scenario_.step_s;
  const bus::AircraftState x = node::state_sample(k_, step_time(k_, dt), plant_.state());  // plant publishes x_k
  const bus::Reference r = guidance_.reference_for(x);                                     // guidance: r_k
  const bus::VirtualCommand v = controller_.command_for(x, to_vector<kAxes>(r.r), dt);     // controller: v_k
  const bus::SurfaceCommand u = allocator_.command_for(v, dt);                             // allocator: u_k
  const SurfaceVector uk = to_vector<kSurfaces>(u.u);
  const bus::SurfaceState gamma = bank_.state_for(k_, uk, dt, node::lineage_of(u), false);  // gamma_k
  const SurfaceVector gk = to_vector<kSurfaces>(gamma.gamma);
  plant_.step(gk, x.sim_time_s, dt);  // plant: x_{k+1}
  // The health after actuator step k reaches the allocator for step k+1, as on fcs/surface_state (or,
  // reconfiguring from detection, the FDIR's diagnosis of step k, as on fcs/surface_diagnosis).
  const Reconfiguration from = scenario_.allocator.reconfiguration;
  if (fdir_) {
    const bus::SurfaceDiagnosis d = fdir_->diagnose(gamma, &x, dt);
    if (from == Reconfiguration::kDetected) allocator_.take_diagnosis(d);
  }
  if (from == Reconfiguration::kTruth) allocator_.take_health(gamma);
  row.step = k_;
  row.t_s = x.sim_time_s;
  row.x = to_vector<kStates>(x.x);
  row.r = to_vector<kAxes>(r.r);
  row.v = to_vector<kAxes>(v.v);
  row.u = uk;
  row.gamma = gk;
  if (diag != nullptr) *diag = node::diagnostics_of(v);
  ++k_;
}

}  // namespace fcs
