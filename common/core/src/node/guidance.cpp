#include "fcs/node/guidance.hpp"

#include "fcs/trace.hpp"

namespace fcs::node {

GuidanceNode::GuidanceNode(const Scenario& scenario, Mode mode, const NodeSettings& settings, NodeIo& io)
    : LoopNode(std::string(name::kGuidance), scenario, mode, settings, io),
      reference_(scenario.reference),
      state_(add_input(topic::kAircraftState)) {}

ReferenceSample GuidanceNode::reference_for(const StateSample& x) const {
  const double t_s = step_time(x.step, scenario_.step_s);
  return ReferenceSample{x.step, t_s, reference_.evaluate(t_s)};
}

void GuidanceNode::on_state(const StateSample& x, TimePoint received) {
  if (!admit(state_, x.step, x.t_s, received)) return;
  const ReferenceSample r = reference_for(x);
  publish_reference(r);
  io_.output(r.step, r.t_s, received);
}

}  // namespace fcs::node
