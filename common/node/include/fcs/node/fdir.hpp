// fdir: gamma_k and the command u_k the surfaces followed (fcs/surface_state) -> FaultDetector ->
// each surface's diagnosis (fcs/surface_diagnosis), with an event at each detection, change of
// condition and recovery; then the preset's watch table (fields of aircraft_state, surface_state and
// this diagnosis against limits), whose actions raise events, or isolate or park a surface, or switch
// the allocator preset, through the diagnosis. The thresholds and the watches' limits are run-time
// parameters.
// While the actuator bank is in fail-safe nothing is judged. Lockstep answers every step in order
// (the allocator pairs step k's diagnosis with its step k+1, as it does the truth), and a table that
// watches aircraft_state waits for that step's aircraft_state too.
#pragma once

#include "fcs/fdir.hpp"
#include "fcs/node/loop_node.hpp"
#include "fcs/node/samples.hpp"
#include "fcs/node/watch.hpp"

#include <array>
#include <functional>
#include <map>
#include <optional>
#include <vector>

namespace fcs::node {

class FdirNode final : public LoopNode {
 public:
  FdirNode(const Scenario& scenario, Mode mode, const NodeSettings& settings, NodeIo& io);
  std::function<void(const bus::SurfaceDiagnosis&)> publish_diagnosis;

  void on_surface_state(const bus::SurfaceState& s, TimePoint received);
  // Only when the watch table reads fcs/aircraft_state (reads_aircraft_state).
  void on_aircraft_state(const bus::AircraftState& x, TimePoint received);
  bool reads_aircraft_state() const { return watches_.reads(topic::kAircraftState); }
  // The step itself, shared with the in-process loop: `state` is aircraft_state of the step (or the
  // newest one, realtime), nullptr when none arrived.
  bus::SurfaceDiagnosis diagnose(const bus::SurfaceState& s, const bus::AircraftState* state, double dt_s);
  // Every detection so far (surface, condition, detection step), for metrics.json.
  const std::vector<FdirDetectionRecord>& detections() const { return detections_; }

 private:
  void process(const bus::SurfaceState& s, const bus::AircraftState* state, TimePoint received);
  void announce(int surface, DiagnosisChange change, const bus::SurfaceState& s);
  void run_watches(const bus::SurfaceState& s, const bus::AircraftState* state,
                   std::array<SurfaceDiagnosis, kSurfaces>& surfaces, bus::SurfaceDiagnosis& d);
  void fire(const WatchOutcome& o, const bus::SurfaceState& s);
  void isolate(int watch, const WatchOutcome& o, const bus::SurfaceState& s);

  FaultDetector detector_;
  WatchTable watches_;
  Input& state_input_;
  Tunables& parameters_;
  Input* aircraft_input_ = nullptr;
  std::int64_t last_step_ = -1;
  std::vector<FdirDetectionRecord> detections_;
  // Surfaces a watch's action isolated: the diagnosis they keep for the rest of the run.
  std::array<std::optional<SurfaceDiagnosis>, kSurfaces> isolated_{};
  std::array<bool, kSurfaces> parked_{};  // parked by an action: held at the fail-safe position
  int allocator_action_ = -1;             // the switch_allocator action in force
  // Lockstep: aircraft_state by step, and a surface_state that waits for its step's aircraft_state.
  std::map<std::int64_t, bus::AircraftState> states_;
  std::optional<std::pair<bus::SurfaceState, TimePoint>> waiting_;
  std::optional<bus::AircraftState> latest_state_;  // realtime
};

}  // namespace fcs::node
