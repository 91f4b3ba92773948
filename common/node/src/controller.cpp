#include "fcs/node/controller.hpp"

#include "fcs/components.hpp"
#include "fcs/trace.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace fcs::node {

ControllerNode::ControllerNode(std::string name, const Scenario& scenario, Mode mode, const NodeSettings& settings,
                               NodeIo& io)
    : LoopNode(std::move(name), scenario, mode, settings, io),
      controller_(make_controller(scenario)),
      state_input_(add_input(topic::kAircraftState)),
      reference_input_(add_input(topic::kReference)),
      parameters_(enable_parameters()) {
  ports_.input<bus::AircraftState>(topic::kAircraftState,
                                   [this](const bus::AircraftState& x, TimePoint t) { on_state(x, t); });
  ports_.input<bus::Reference>(topic::kReference, [this](const bus::Reference& r, TimePoint t) { on_reference(r, t); });
  ports_.output(topic::kVirtualCommand, publish_command);
}

void ControllerNode::retune() {
  std::unique_ptr<Controller> next = make_controller(parameters_.tuned());
  auto* from = dynamic_cast<AdaptiveNnController*>(controller_.get());
  auto* to = dynamic_cast<AdaptiveNnController*>(next.get());
  if (from != nullptr && to != nullptr) to->set_weights(from->weights());
  controller_ = std::move(next);
}

bus::VirtualCommand ControllerNode::command_for(const bus::AircraftState& x, const AxisVector& r, double dt_s) {
  if (parameters_.at_boundary(x.step)) retune();
  ControllerDiagnostics diag;
  const AxisVector v = controller_->step(state_of(x), r, dt_s, &diag);
  return virtual_command_sample(x.step, step_time(x.step, scenario_.step_s), v, diag, r);
}

void ControllerNode::on_state(const bus::AircraftState& x, TimePoint received) {
  if (!admit(state_input_, x.step, x.sim_time_s, received)) return;
  state_ = Latest<bus::AircraftState>{x.step, x, received};
  maybe_step();
}

void ControllerNode::on_reference(const bus::Reference& r, TimePoint received) {
  if (!admit(reference_input_, r.step, r.sim_time_s, received)) return;
  reference_ = Latest<AxisVector>{r.step, to_vector<kAxes>(r.r), received};
  if (lockstep()) maybe_step();
}

void ControllerNode::maybe_step() {
  if (!state_ || !reference_ || state_->step <= last_step_) return;
  if (lockstep() && reference_->step != state_->step) return;
  const std::int64_t k = state_->step;
  const bus::VirtualCommand c = command_for(state_->value, reference_->value, span_dt(k, last_step_));
  publish_command(c);
  last_step_ = k;
  io_.output(k, c.sim_time_s, std::max(state_->received, reference_->received));
  // The shadow check: both instances log this at the same steps, so their weights can be compared.
  if (k % settings_.weight_log_period_steps == 0) {
    io_.log(LogLevel::kInfo, fmt::format("{}: step {} weight_norm {:.17g} v {:.17g} {:.17g} {:.17g}", name_, k,
                                         c.weight_norm, c.v[0], c.v[1], c.v[2]));
  }
}

void ControllerNode::on_twin_silent(const std::string& twin) {
  if (name_ == name::kControllerStandby && twin == name::kController) {
    io_.log(LogLevel::kWarn, name_ +
                                 ": the primary controller went silent; the readers take this standby's commands "
                                 "(ownership moved when its deadline or liveliness lapsed)");
    raise(EventId::kStandbyTakeover, Severity::kWarning, last_step_, -1,
          "the primary controller went silent after step " + std::to_string(last_step_) +
              ": the standby's commands count from now on");
  } else if (name_ == name::kController && twin == name::kControllerStandby) {
    io_.log(LogLevel::kWarn, name_ + ": the hot standby went silent; this controller carries on alone");
  }
}

}  // namespace fcs::node
