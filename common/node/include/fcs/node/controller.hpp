// controller: x_k + r_k -> Controller::step (eq. 28-31) -> v_k; k1, k2, Gamma and delta are run-time
// parameters (a change redesigns the controller at the step boundary and keeps W_hat). The hot standby runs this same
// node on the same samples, so its adaptive weights stay those of the primary; which one's commands count is the
// transport's (EXCLUSIVE ownership of fcs/virtual_command).
#pragma once

#include "fcs/controller.hpp"
#include "fcs/node/loop_node.hpp"
#include "fcs/node/samples.hpp"

#include <functional>
#include <memory>
#include <optional>

namespace fcs::node {

class ControllerNode final : public LoopNode {
 public:
  // name: controller, or controller_standby for the hot standby.
  ControllerNode(std::string name, const Scenario& scenario, Mode mode, const NodeSettings& settings, NodeIo& io);
  std::function<void(const bus::VirtualCommand&)> publish_command;

  // Lockstep: v_k needs x_k and r_k of the same step (whichever arrives second triggers it).
  // Realtime: each new state is answered at once with the latest reference.
  void on_state(const bus::AircraftState& x, TimePoint received);
  void on_reference(const bus::Reference& r, TimePoint received);
  // The other controller instance went silent: says who carries fcs/virtual_command now.
  void on_twin_silent(const std::string& twin);

  // The step itself, shared with the in-process loop.
  bus::VirtualCommand command_for(const bus::AircraftState& x, const AxisVector& r, double dt_s);
  const Controller& controller() const { return *controller_; }
  Controller& controller() { return *controller_; }

 private:
  template <class V>
  struct Latest {
    std::int64_t step;
    V value;
    TimePoint received;
  };
  void maybe_step();
  // A change of its gains: the controller rebuilt from the tuned scenario, its adaptive weights kept.
  void retune();

  std::unique_ptr<Controller> controller_;
  Input& state_input_;
  Input& reference_input_;
  Tunables& parameters_;
  std::optional<Latest<bus::AircraftState>> state_;
  std::optional<Latest<AxisVector>> reference_;
  std::int64_t last_step_ = -1;
};

}  // namespace fcs::node
