// guidance: x_k -> ReferenceProfile::evaluate(t_k) -> r_k (SPEC A10); the reference steps' heights are
// run-time parameters (reference[i].value_deg, value_deg_s).
#pragma once

#include "fcs/node/loop_node.hpp"
#include "fcs/node/samples.hpp"
#include "fcs/reference.hpp"

#include <functional>

namespace fcs::node {

class GuidanceNode final : public LoopNode {
 public:
  GuidanceNode(const Scenario& scenario, Mode mode, const NodeSettings& settings, NodeIo& io);
  std::function<void(const bus::Reference&)> publish_reference;

  void on_state(const bus::AircraftState& x, TimePoint received);
  // The step itself, shared with the in-process loop (the references' run-time changes due at it first).
  bus::Reference reference_for(const bus::AircraftState& x);

 private:
  ReferenceProfile reference_;
  Input& state_;
  Tunables& parameters_;
};

}  // namespace fcs::node
