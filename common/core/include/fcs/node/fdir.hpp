// fdir: gamma_k and the command u_k the surfaces followed (fcs/surface_state) -> FaultDetector ->
// each surface's diagnosis (fcs/surface_diagnosis), with an event at each detection, change of
// condition and recovery. While the actuator bank is in fail-safe nothing is judged. Lockstep answers
// every step in order (the allocator pairs step k's diagnosis with its step k+1, as it does the truth).
#pragma once

#include "fcs/fdir.hpp"
#include "fcs/node/loop_node.hpp"
#include "fcs/node/samples.hpp"

#include <functional>
#include <vector>

namespace fcs::node {

class FdirNode final : public LoopNode {
 public:
  FdirNode(const Scenario& scenario, Mode mode, const NodeSettings& settings, NodeIo& io);
  std::function<void(const SurfaceDiagnosisSample&)> publish_diagnosis;

  void on_surface_state(const SurfaceStateSample& s, TimePoint received);
  // The step itself, shared with the in-process loop.
  SurfaceDiagnosisSample diagnose(const SurfaceStateSample& s, double dt_s);
  // Every detection so far (surface, condition, detection step), for metrics.json.
  const std::vector<FdirDetectionRecord>& detections() const { return detections_; }

 private:
  void announce(int surface, DiagnosisChange change, const SurfaceStateSample& s);

  FaultDetector detector_;
  Input& state_input_;
  std::int64_t last_step_ = -1;
  std::vector<FdirDetectionRecord> detections_;
};

}  // namespace fcs::node
