#include "fcs/node/guidance.hpp"

#include "fcs/trace.hpp"

namespace fcs::node {

GuidanceNode::GuidanceNode(const Scenario& scenario, Mode mode, const NodeSettings& settings, NodeIo& io)
    : LoopNode(std::string(name::kGuidance), scenario, mode, settings, io),
      reference_(scenario.reference),
      state_(add_input(topic::kAircraftState)),
      parameters_(enable_parameters()) {
  ports_.input<bus::AircraftState>(topic::kAircraftState,
                                   [this](const bus::AircraftState& x, TimePoint t) { on_state(x, t); });
  ports_.output(topic::kReference, publish_reference);
}

bus::Reference GuidanceNode::reference_for(const bus::AircraftState& x) {
  if (parameters_.at_boundary(x.step)) reference_ = parameters_.tuned().reference;
  bus::Reference r;
  r.step = x.step;
  r.sim_time_s = step_time(x.step, scenario_.step_s);
  r.r = to_array<kAxes>(reference_.evaluate(r.sim_time_s));
  return r;
}

void GuidanceNode::on_state(const bus::AircraftState& x, TimePoint received) {
  if (!admit(state_, x.step, x.sim_time_s, received)) return;
  const bus::Reference r = reference_for(x);
  publish_reference(r);
  io_.output(r.step, r.sim_time_s, received);
}

}  // namespace fcs::node
