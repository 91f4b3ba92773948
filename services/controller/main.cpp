// fcs-controller: fcs/aircraft_state (x_k) + fcs/reference (r_k) -> Controller::step -> fcs/virtual_command (v_k)
#include "fcs/closed_loop.hpp"
#include "fcs/service/service.hpp"
#include "fcs/service/translate.hpp"
#include "fcs/trace.hpp"

#include <spdlog/spdlog.h>

#include <optional>

namespace fcs::service {
namespace {

class ControllerService final : public Service {
 public:
  ControllerService(RunContext ctx, EventQueue& events)
      : Service(name::kController, std::move(ctx), events),
        controller_(make_controller(scenario_)),
        state_gate_(make_gate()),
        reference_gate_(make_gate()),
        command_writer_(publish_loop<msg::VirtualCommand>(topic::kVirtualCommand)) {
    subscribe_loop<msg::AircraftState>(topic::kAircraftState, state_gate_,
                                       [this](const msg::AircraftState& x, const SampleMeta& meta) {
                                         state_ = Input<StateVector>{x.step(), state_of(x), meta.received};
                                         maybe_step();
                                       });
    subscribe_loop<msg::Reference>(topic::kReference, reference_gate_,
                                   [this](const msg::Reference& r, const SampleMeta& meta) {
                                     reference_ = Input<AxisVector>{r.step(), reference_of(r), meta.received};
                                     if (mode_ == Mode::kLockstep) maybe_step();
                                   });
    const ControllerDesign& d = controller_->design();
    spdlog::info("controller: {} (k1 {}, Riccati relative residual {:.3g}, rcond {:.3g})", controller_->name(), d.k1,
                 d.riccati_relative_residual, d.riccati_rcond);
  }

 private:
  template <class V>
  struct Input {
    std::int64_t step;
    V value;
    Clock::time_point received;
  };

  // Lockstep: v_k needs x_k and r_k of the same step (whichever arrives second triggers it).
  // Realtime: each new state is answered at once with the latest reference.
  void maybe_step() {
    if (!state_ || !reference_ || state_->step <= last_step_) return;
    if (mode_ == Mode::kLockstep && reference_->step != state_->step) return;
    const std::int64_t k = state_->step;
    const double dt_s = mode_ == Mode::kLockstep || last_step_ < 0
                            ? scenario_.step_s
                            : static_cast<double>(k - last_step_) * scenario_.step_s;
    ControllerDiagnostics diag;
    const AxisVector v = controller_->step(state_->value, reference_->value, dt_s, &diag);
    const double t_s = step_time(k, scenario_.step_s);
    if (!command_writer_.write(make_virtual_command(k, t_s, v, diag))) {
      spdlog::warn("controller: writing virtual command of step {} failed", k);
    }
    last_step_ = k;
    record_output(k, t_s, std::max(state_->received, reference_->received));
  }

  std::unique_ptr<Controller> controller_;
  StepGate state_gate_;
  StepGate reference_gate_;
  Writer<msg::VirtualCommand>& command_writer_;
  std::optional<Input<StateVector>> state_;
  std::optional<Input<AxisVector>> reference_;
  std::int64_t last_step_ = -1;
};

}  // namespace
}  // namespace fcs::service

int main(int argc, char** argv) {
  using namespace fcs::service;
  const ServiceInfo info{name::kController, "fcs-controller",
                         "the virtual command v for each aircraft state and reference (eq. 28-31)"};
  return service_main(argc, argv, info, [](RunContext ctx, EventQueue& events) {
    return std::make_unique<ControllerService>(std::move(ctx), events);
  });
}
