// fcs-actuator-bank: fcs/surface_command (u_k) -> ActuatorStage::step -> fcs/surface_state (gamma_k), fcs/surface_health
//   faults: the scenario's, plus fcs/fault_command (validated, applied at its activation sim time); every
//   change of a surface's health, and every fault command handled (accepted or refused), goes out on
//   fcs/surface_health (transient-local, keyed by surface).
//   realtime fail-safe: surface_command deadline missed -> FailsafeMonitor (hold, then slew clocked by fcs/aircraft_state)
#include "fcs/closed_loop.hpp"
#include "fcs/failsafe.hpp"
#include "fcs/service/service.hpp"
#include "fcs/service/translate.hpp"
#include "fcs/trace.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

namespace fcs::service {
namespace {

class ActuatorBankService final : public Service {
 public:
  ActuatorBankService(RunContext ctx, EventQueue& events)
      : Service(name::kActuatorBank, std::move(ctx), events),
        stage_(make_actuator_stage(scenario_)),
        failsafe_(scenario_.aircraft.limits, config_.failsafe_hold_ms * 1e-3),
        command_gate_(make_gate()),
        state_gate_(make_gate()),
        surface_writer_(publish_loop<msg::SurfaceState>(topic::kSurfaceState)),
        health_writer_(bus_.writer<msg::SurfaceHealth>(topic::kSurfaceHealth, profile::kSurfaceKeyedWriter, {})) {
    auto& commands = subscribe_loop<msg::SurfaceCommand>(
        topic::kSurfaceCommand, command_gate_,
        [this](const msg::SurfaceCommand& u, const SampleMeta& meta) { on_command(u, meta); });
    command_deadline_ms_ = commands.deadline_s() * 1e3;
    if (mode_ == Mode::kRealtime) {
      // The fail-safe runs on the loop's own clock: one actuator step per aircraft state while
      // commands are missing, with the step and sim time of that state.
      subscribe_loop<msg::AircraftState>(topic::kAircraftState, state_gate_,
                                         [this](const msg::AircraftState& x, const SampleMeta& meta) { on_state(x, meta); });
      spdlog::info("actuator_bank: fail-safe after a missed surface_command deadline of {:.1f} ms plus a hold of {:.1f} ms",
                   command_deadline_ms_, config_.failsafe_hold_ms);
    }
    bus_.reader<msg::FaultCommand>(topic::kFaultCommand, profile::kSurfaceKeyedReader, {}, Dispatch::kInline,
                                   [this](const msg::FaultCommand& c, const SampleMeta&) { on_fault_command(c); });
    for (int i = 0; i < kSurfaces; ++i) health_[static_cast<std::size_t>(i)] = stage_.health(i, 0.0);
    publish_health("healthy");
  }

 private:
  static double now_s() { return to_seconds(Clock::now()); }
  ActuatorBank& bank() { return stage_.bank(); }

  // A fault command from the bus (fcs-fault, or anyone): validated as the CLI does, then scheduled at
  // its activation sim time (FAULT_NONE clears). Refusals are counted, logged and reported.
  void on_fault_command(const msg::FaultCommand& c) {
    const FaultRequest r = fault_request_of(c);
    const std::string surface = c.surface().to_string();
    std::string reason = r.error;
    if (reason.empty() && !r.clear) {
      try {
        stage_.schedule_fault(r.surface, r.spec);
      } catch (const std::invalid_argument& e) {
        reason = e.what();
      }
    }
    if (!reason.empty()) {
      bool non_finite = false;
      for (double x : {c.activation_time_s(), c.duration_s(), c.stuck_angle_rad(), c.factor(), c.bias_rad(), c.growth_rad(),
                       c.oscillation_amplitude_rad(), c.oscillation_frequency_hz()}) {
        non_finite = non_finite || !std::isfinite(x);
      }
      reject(topic::kFaultCommand, Verdict{non_finite ? Rejection::kNonFinite : Rejection::kOutOfRange,
                                           "fault command " + std::to_string(c.command_id()) + " for '" + surface +
                                               "' refused: " + reason});
      if (r.surface >= 0) {
        const auto i = static_cast<std::size_t>(r.surface);
        last_command_[i] = c.command_id();
        refused_[i] = true;
        publish_surface_health(r.surface, "refused fault command " + std::to_string(c.command_id()) + ": " + reason);
      }
      return;
    }
    const auto i = static_cast<std::size_t>(r.surface);
    last_command_[i] = c.command_id();
    refused_[i] = false;
    std::string detail;
    if (r.clear) {
      stage_.clear_faults(r.surface);
      health_[i] = stage_.health(r.surface, produced_t_s_);
      detail = "fault command " + std::to_string(c.command_id()) + ": faults cleared";
    } else {
      detail = "fault command " + std::to_string(c.command_id()) + ": " + fault_type_name(r.spec.type) +
               " scheduled at " + std::to_string(r.spec.activation_s) + " s";
    }
    spdlog::info("actuator_bank: {} on {}", detail, surface);
    publish_surface_health(r.surface, detail);
  }

  // After a step: publish the surfaces whose health changed.
  void update_health(double t_s) {
    for (int i = 0; i < kSurfaces; ++i) {
      const auto j = static_cast<std::size_t>(i);
      const SurfaceHealth h = stage_.health(i, t_s);
      const SurfaceHealth& o = health_[j];
      const bool changed = h.fault_active != o.fault_active || h.type != o.type || h.fault_id != o.fault_id ||
                           h.effectiveness != o.effectiveness || h.position_fixed != o.position_fixed ||
                           (h.position_fixed && h.fixed_position_rad != o.fixed_position_rad);
      health_[j] = h;
      if (changed) {
        publish_surface_health(i, h.fault_active ? std::string("fault ") + fault_type_name(*h.type) + " active"
                                                 : std::string("healthy"));
      }
    }
  }

  // dt of the actuator step answering step k: lockstep (and every consecutive step) uses dt
  // itself, as the in-process loop does; realtime spans the steps since the chain last moved.
  double step_dt(std::int64_t k) const {
    if (mode_ == Mode::kLockstep || actuated_step_ < 0) return scenario_.step_s;
    return static_cast<double>(k - actuated_step_) * scenario_.step_s;
  }

  void on_command(const msg::SurfaceCommand& cmd, const SampleMeta& meta) {
    const std::int64_t k = cmd.step();
    const SurfaceVector u = surface_command_of(cmd);
    const bool resumed = failsafe_.on_command(u, now_s());
    if (k <= produced_step_) {
      // The fail-safe answered this step already (it ticks on states, which run ahead of the
      // commands derived from them): the command stream is back, but this command is behind the
      // surfaces. The next ones catch up within the chain's latency.
      if (resumed) report_resumed(k);
      return reject(topic::kSurfaceCommand,
                    Verdict{Rejection::kStale, "step " + std::to_string(k) + " already answered by the fail-safe"});
    }
    if (mode_ == Mode::kRealtime && actuated_step_ < 0 && k > 0) join_at(k, u);
    const double dt_s = step_dt(k);
    const double t_s = step_time(k, scenario_.step_s);
    const SurfaceVector gamma = stage_.step(u, t_s, dt_s);
    lineage_ = lineage_of(cmd);
    emit(k, t_s, gamma, false, meta.received);
    if (resumed) report_resumed(k);
  }

  // Realtime, (re)started while the loop runs (docs/RESILIENCE.md, own restart): the first command is
  // for step k > 0. The surfaces are not at the initial state but wherever the loop left them, and
  // the bus has no record of that (surface_state is volatile, and the transient-local surface_health
  // of the previous instance died with its writer): each chain starts at rest at that command -- the
  // allocator holds its command while surface_state is missing, so it is the command the surfaces
  // last followed. Faults: the scenario's are scheduled by sim time (those due are installed at this
  // step), fault commands still on the bus arrived from the transient-local fault_command.
  void join_at(std::int64_t k, const SurfaceVector& u) {
    for (int i = 0; i < kSurfaces; ++i) bank().channel(i).start_at_rest(u[i]);
    actuated_step_ = k - 1;
    std::string positions;
    for (int i = 0; i < kSurfaces; ++i) positions += fmt::format("{}{:.4f}", i ? " " : "", bank().output()[i]);
    spdlog::info("actuator_bank: joined the running loop at step {}: surfaces start at rest at the first command "
                 "(gamma {} rad)", k, positions);
  }

  void report_resumed(std::int64_t k) {
    spdlog::info("fail-safe ended: surface commands returned at step {}; following commands again", k);
    set_state(msg::SERVICE_RUNNING, "surface commands returned");
    publish_health("healthy: surface commands returned");
  }

  // The skeleton's gap watch: surface_command missed its deadline (no command for longer than it).
  void on_input_lost(const char* topic_name) override {
    if (std::string_view(topic_name) == topic::kSurfaceCommand) on_command_deadline_missed();
  }

  void on_command_deadline_missed() {
    // Only a stream that has started can stop (the deadline clock may run before the first command).
    if (state() != msg::SERVICE_RUNNING || failsafe_.active() || failsafe_.last_command_s() < 0.0) return;
    // The miss is queued behind samples: a command may have arrived since it was signalled.
    const double silent_ms = (now_s() - failsafe_.last_command_s()) * 1e3;
    if (silent_ms < command_deadline_ms_) return;
    failsafe_.on_deadline_missed(now_s());
    spdlog::warn("fail-safe holding: {:.1f} ms without surface_command (deadline {:.1f} ms); holding the last command for {:.1f} ms",
                 silent_ms, command_deadline_ms_, config_.failsafe_hold_ms);
    set_state(msg::SERVICE_FAILSAFE, "surface_command deadline missed: holding the last command");
    publish_health("fail-safe: holding the last command");
  }

  void on_state(const msg::AircraftState& x, const SampleMeta& meta) {
    if (!failsafe_.active()) return;
    const FailsafePhase before = failsafe_.phase();
    failsafe_.update(now_s());
    // Holding: the surfaces stay where the last command put them. Slewing: one actuator step per
    // state not yet answered by a command.
    if (failsafe_.drives_surfaces() && x.step() > produced_step_) {
      const std::int64_t k = x.step();
      // The surfaces stood still while holding: slewing starts from now, one step at a time.
      if (before == FailsafePhase::kHolding) actuated_step_ = k - 1;
      SurfaceVector previous;
      for (int i = 0; i < kSurfaces; ++i) previous[i] = bank().channel(i).previous_command();
      const double dt_s = step_dt(k);
      const SurfaceVector u = failsafe_.command(now_s(), dt_s, previous);
      const double t_s = step_time(k, scenario_.step_s);
      const SurfaceVector gamma = stage_.step(u, t_s, dt_s);
      lineage_.u = u;  // r and v stay those of the last command
      emit(k, t_s, gamma, true, meta.received);
    }
    if (before == FailsafePhase::kHolding && failsafe_.drives_surfaces()) report_phase(FailsafePhase::kSlewing, x.step());
    if (failsafe_.phase() == FailsafePhase::kAtFailsafe && before != FailsafePhase::kAtFailsafe) {
      report_phase(FailsafePhase::kAtFailsafe, x.step());
    }
  }

  void report_phase(FailsafePhase phase, std::int64_t k) {
    const double silent_ms = (now_s() - failsafe_.last_command_s()) * 1e3;
    if (phase == FailsafePhase::kSlewing) {
      spdlog::warn("fail-safe slewing: {:.1f} ms without surface_command (deadline {:.1f} ms + hold {:.1f} ms); "
                   "slewing to the fail-safe positions at the rate limits from step {}",
                   silent_ms, command_deadline_ms_, config_.failsafe_hold_ms, k);
      set_state(msg::SERVICE_FAILSAFE, "slewing to the fail-safe positions");
      publish_health("fail-safe: slewing to the fail-safe position");
    } else if (phase == FailsafePhase::kAtFailsafe) {
      spdlog::warn("fail-safe reached: every surface at its fail-safe position at step {}, {:.1f} ms without surface_command",
                   k, silent_ms);
      set_state(msg::SERVICE_FAILSAFE, "every surface at its fail-safe position");
      publish_health("fail-safe: at the fail-safe position");
    }
  }

  void emit(std::int64_t k, double t_s, const SurfaceVector& gamma, bool failsafe, Clock::time_point received) {
    produced_step_ = k;
    produced_t_s_ = t_s;
    update_health(t_s);
    if (!surface_writer_.write(make_surface_state(k, t_s, gamma, failsafe, lineage_, &health_))) {
      spdlog::warn("actuator_bank: writing surface state of step {} failed", k);
    }
    produced_step_ = k;
    actuated_step_ = k;
    produced_t_s_ = t_s;
    record_output(k, t_s, received);
  }

  void publish_health(const std::string& detail) {
    for (int i = 0; i < kSurfaces; ++i) publish_surface_health(i, detail);
  }

  void publish_surface_health(int i, const std::string& detail) {
    const auto j = static_cast<std::size_t>(i);
    const SurfaceHealth& s = health_[j];
    msg::SurfaceHealth h = blank<msg::SurfaceHealth>();
    h.surface(std::string(kSurfaceNames[j]));
    h.step(produced_step_);
    h.sim_time_s(produced_t_s_);
    h.active_fault(s.fault_active ? fault_type_msg(s.type) : msg::FAULT_NONE);
    h.fault_command_id(s.fault_active ? std::strtoull(s.fault_id.c_str(), nullptr, 10) : 0);
    h.effectiveness(s.effectiveness);
    h.position_fixed(s.position_fixed);
    h.fixed_position_rad(s.position_fixed ? s.fixed_position_rad : 0.0);
    h.failsafe(failsafe_.active());
    h.failsafe_position_rad(failsafe_.failsafe_positions()[i]);
    h.position_rad(bank().output()[i]);
    h.detail(detail.substr(0, 255));
    h.last_command_id(last_command_[j]);
    h.last_command_refused(refused_[j]);
    if (!health_writer_.write(h)) spdlog::warn("actuator_bank: writing surface health failed");
  }

  ActuatorStage stage_;
  std::array<SurfaceHealth, kSurfaces> health_{};
  std::array<std::uint64_t, kSurfaces> last_command_{};
  Lineage lineage_;  // of the surface state being produced: the last command's r, v and the u followed
  std::array<bool, kSurfaces> refused_{};
  FailsafeMonitor failsafe_;
  StepGate command_gate_;
  StepGate state_gate_;
  Writer<msg::SurfaceState>& surface_writer_;
  Writer<msg::SurfaceHealth>& health_writer_;
  double command_deadline_ms_ = HUGE_VAL;
  std::int64_t produced_step_ = -1;  // last step answered on surface_state
  std::int64_t actuated_step_ = -1;  // last step the actuator chain was stepped for
  double produced_t_s_ = 0.0;
};

}  // namespace
}  // namespace fcs::service

int main(int argc, char** argv) {
  using namespace fcs::service;
  const ServiceInfo info{name::kActuatorBank, "fcs-actuator-bank",
                         "the five surfaces' actuator chains (SPEC §4): deflections gamma for each command u"};
  return service_main(argc, argv, info, [](RunContext ctx, EventQueue& events) {
    return std::make_unique<ActuatorBankService>(std::move(ctx), events);
  });
}
