// fcs-controller: fcs/aircraft_state (x_k) + fcs/reference (r_k) -> Controller::step -> fcs/virtual_command (v_k)
//   --standby (realtime only): the hot standby, controller_standby. It runs the same controller on the
//   same samples (so its adaptive weights stay those of the primary) and publishes v_k too, at a lower
//   EXCLUSIVE ownership strength (config/services.yaml controller.*): readers drop its samples until
//   the primary misses their deadline or its liveliness lapses, then take the standby's.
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
  ControllerService(RunContext ctx, EventQueue& events, bool standby)
      : Service(standby ? name::kControllerStandby : name::kController, std::move(ctx), events),
        standby_(standby),
        controller_(make_controller(scenario_)),
        state_gate_(make_gate()),
        reference_gate_(make_gate()),
        command_writer_(publish_loop<msg::VirtualCommand>(
            topic::kVirtualCommand, static_cast<std::uint32_t>(standby_ ? config_.controller.ownership_strength_standby
                                                                        : config_.controller.ownership_strength_primary))) {
    if (standby_ && !command_writer_.exclusive_ownership()) {
      throw config::ConfigError(std::string("--standby: the QoS profile ") +
                                profile::loop_writer(topic::kVirtualCommand, mode_) +
                                " must have EXCLUSIVE ownership, or readers would take both controllers' commands");
    }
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
    spdlog::info("{}: {} (k1 {}, Riccati relative residual {:.3g}, rcond {:.3g}); fcs/virtual_command ownership "
                 "strength {}", name_, controller_->name(), d.k1, d.riccati_relative_residual, d.riccati_rcond,
                 standby_ ? config_.controller.ownership_strength_standby : config_.controller.ownership_strength_primary);
  }

 private:
  // The other controller instance went silent: say who has fcs/virtual_command now.
  void on_peer_silent(const std::string& service) override {
    if (standby_ && service == name::kController) {
      spdlog::warn("{}: the primary controller went silent; the readers take this standby's commands "
                   "(ownership moved when its deadline or liveliness lapsed)", name_);
    } else if (!standby_ && service == name::kControllerStandby) {
      spdlog::warn("{}: the hot standby went silent; this controller carries on alone", name_);
    }
    Service::on_peer_silent(service);
  }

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
    if (!command_writer_.write(make_virtual_command(k, t_s, v, diag, reference_->value))) {
      spdlog::warn("controller: writing virtual command of step {} failed", k);
    }
    last_step_ = k;
    record_output(k, t_s, std::max(state_->received, reference_->received));
    // The shadow check: both instances log this at the same steps, so their weights can be compared.
    if (k % config_.controller.weight_log_period_steps == 0) {
      spdlog::info("{}: step {} weight_norm {:.17g} v {:.17g} {:.17g} {:.17g}", name_, k, diag.weight_norm, v[0], v[1],
                   v[2]);
    }
  }

  const bool standby_;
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
                         "the virtual command v for each aircraft state and reference (eq. 28-31)", false, true};
  return service_main(argc, argv, info, [](RunContext ctx, EventQueue& events) {
    const bool standby = ctx.options.standby;
    return std::make_unique<ControllerService>(std::move(ctx), events, standby);
  });
}
