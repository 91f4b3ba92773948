#include "fcs/node/actuator_bank.hpp"

#include "fcs/components.hpp"

#include "fcs/trace.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

namespace fcs::node {

ActuatorBankNode::ActuatorBankNode(const Scenario& scenario, Mode mode, const NodeSettings& settings, NodeIo& io)
    : LoopNode(std::string(name::kActuatorBank), scenario, mode, settings, io),
      stage_(make_actuator_stage(scenario)),
      failsafe_(scenario.aircraft.limits, settings.failsafe_hold_ms * 1e-3),
      command_input_(add_input(topic::kSurfaceCommand)) {
  for (int i = 0; i < kSurfaces; ++i) health_[static_cast<std::size_t>(i)] = stage_.health(i, 0.0);
  ports_.input<bus::SurfaceCommand>(topic::kSurfaceCommand,
                                    [this](const bus::SurfaceCommand& u, TimePoint t) { on_command(u, t); });
  // A fault command the transport's value check refuses is still answered: refused, with the reason.
  ports_.input<bus::FaultCommand>(
      topic::kFaultCommand, [this](const bus::FaultCommand& c, TimePoint) { on_fault_command(c); },
      [this](const bus::FaultCommand& c, const Verdict& why) { on_fault_command(c, why); });
  ports_.output(topic::kSurfaceState, publish_state);
  ports_.output(topic::kSurfaceHealth, publish_health);
}

void ActuatorBankNode::start() {
  if (!lockstep()) {
    io_.log(LogLevel::kInfo,
            fmt::format("actuator_bank: fail-safe after a missed surface_command deadline of {:.1f} ms plus a hold of "
                        "{:.1f} ms",
                        command_input_.watch.deadline_ms(), settings_.failsafe_hold_ms));
  }
  publish_all_health("healthy");
}

bus::SurfaceState ActuatorBankNode::state_for(std::int64_t k, const SurfaceVector& u, double dt_s,
                                              const Lineage& lineage, bool failsafe) {
  const double t_s = step_time(k, scenario_.step_s);
  const SurfaceVector gamma = stage_.step(u, t_s, dt_s);
  update_health(t_s);
  return surface_state_sample(k, t_s, gamma, failsafe, lineage, &health_);
}

void ActuatorBankNode::on_fault_command(const bus::FaultCommand& command, const std::optional<Verdict>& invalid) {
  FaultRequest c = fault_request_of(command);
  // The node's own reasons first (they say it in the fault's terms), then the transport's value check.
  std::string reason = c.error;
  if (reason.empty() && !c.clear)
    reason = validate_fault(c.spec, scenario_.aircraft.limits[static_cast<std::size_t>(c.surface)]);
  if (reason.empty() && invalid) reason = invalid->why;
  c.non_finite = c.non_finite || (invalid && invalid->reason == Rejection::kNonFinite);
  if (reason.empty() && !c.clear) {
    try {
      stage_.schedule_fault(c.surface, c.spec);
    } catch (const std::invalid_argument& e) {
      reason = e.what();
    }
  }
  if (!reason.empty()) return refuse_fault_command(c, reason);
  const auto i = static_cast<std::size_t>(c.surface);
  last_command_[i] = c.command_id;
  refused_[i] = false;
  std::string detail;
  if (c.clear) {
    stage_.clear_faults(c.surface);
    health_[i] = stage_.health(c.surface, produced_t_s_);
    detail = "fault command " + std::to_string(c.command_id) + ": faults cleared";
  } else {
    // A fault due already is active from the next step, not "scheduled at" a past time.
    detail = "fault command " + std::to_string(c.command_id) + ": " + fault_type_name(c.spec.type) +
             (c.spec.activation_s <= produced_t_s_ ? fmt::format(" scheduled at once (sim time {:g} s)", produced_t_s_)
                                                   : fmt::format(" scheduled at sim time {:g} s", c.spec.activation_s));
  }
  io_.log(LogLevel::kInfo, "actuator_bank: " + detail + " on " + c.surface_name);
  publish_surface_health(c.surface, detail);
}

// Refusals are counted, logged and reported on the surface's health (when the surface is known).
void ActuatorBankNode::refuse_fault_command(const FaultRequest& c, const std::string& reason) {
  io_.reject(topic::kFaultCommand, Verdict{c.non_finite ? Rejection::kNonFinite : Rejection::kOutOfRange,
                                           "fault command " + std::to_string(c.command_id) + " for '" + c.surface_name +
                                               "' refused: " + reason});
  raise(EventId::kCommandRejected, Severity::kWarning, produced_step_, c.surface,
        "fault command " + std::to_string(c.command_id) + " for '" + c.surface_name + "' refused: " + reason);
  if (c.surface < 0) return;
  const auto i = static_cast<std::size_t>(c.surface);
  last_command_[i] = c.command_id;
  refused_[i] = true;
  publish_surface_health(c.surface, "refused fault command " + std::to_string(c.command_id) + ": " + reason);
}

// After a step: publish the surfaces whose health changed.
void ActuatorBankNode::update_health(double t_s) {
  for (int i = 0; i < kSurfaces; ++i) {
    const auto j = static_cast<std::size_t>(i);
    const SurfaceHealth h = stage_.health(i, t_s);
    const SurfaceHealth& o = health_[j];
    const bool changed = h.fault_active != o.fault_active || h.type != o.type || h.fault_id != o.fault_id ||
                         h.effectiveness != o.effectiveness || h.position_fixed != o.position_fixed ||
                         (h.position_fixed && h.fixed_position_rad != o.fixed_position_rad);
    health_[j] = h;
    if (changed && publish_health) {
      publish_surface_health(
          i, h.fault_active ? std::string("fault ") + fault_type_name(*h.type) + " active" : std::string("healthy"));
    }
  }
}

void ActuatorBankNode::on_command(const bus::SurfaceCommand& cmd, TimePoint received) {
  if (!admit(command_input_, cmd.step, cmd.sim_time_s, received)) return;
  const std::int64_t k = cmd.step;
  const SurfaceVector u = to_vector<kSurfaces>(cmd.u);
  const bool resumed = failsafe_.on_command(u, now_s());
  if (k <= produced_step_) {
    // The fail-safe answered this step already (it ticks on states, which run ahead of the commands
    // derived from them): the stream is back, but this command is behind the surfaces.
    if (resumed) report_resumed(k);
    io_.reject(topic::kSurfaceCommand,
               Verdict{Rejection::kStale, "step " + std::to_string(k) + " already answered by the fail-safe"});
    return;
  }
  if (!lockstep() && actuated_step_ < 0 && k > 0) join_at(k, u);
  lineage_ = lineage_of(cmd);
  clock_origin_step_ = k;
  clock_origin_ = received;
  clock_step_ = k;
  emit(k, u, span_dt(k, actuated_step_), false, received);
  if (resumed) report_resumed(k);
}

// Realtime, (re)started while the loop runs: the first command is for step k > 0. The surfaces are
// wherever the loop left them and the bus has no record of that, so each chain starts at rest at
// that command -- the allocator holds its command while surface_state is missing, so it is the
// command the surfaces last followed.
void ActuatorBankNode::join_at(std::int64_t k, const SurfaceVector& u) {
  for (int i = 0; i < kSurfaces; ++i) bank().channel(i).start_at_rest(u[i]);
  actuated_step_ = k - 1;
  std::string positions;
  for (int i = 0; i < kSurfaces; ++i) positions += fmt::format("{}{:.4f}", i ? " " : "", bank().output()[i]);
  io_.log(LogLevel::kInfo, fmt::format("actuator_bank: joined the running loop at step {}: surfaces start at rest at "
                                       "the first command (gamma {} rad)",
                                       k, positions));
}

void ActuatorBankNode::report_resumed(std::int64_t k) {
  io_.log(LogLevel::kInfo,
          fmt::format("fail-safe ended: surface commands returned at step {}; following commands again", k));
  io_.set_state(ServiceState::kRunning, "surface commands returned");
  raise(EventId::kFailsafeExited, Severity::kInfo, k, -1,
        fmt::format("surface commands returned at step {}: following commands again", k));
  publish_all_health("healthy: surface commands returned");
}

void ActuatorBankNode::on_input_lost(const char* topic_name) {
  if (std::string_view(topic_name) == topic::kSurfaceCommand) on_command_deadline_missed();
}

void ActuatorBankNode::on_command_deadline_missed() {
  // Only a stream that has started can stop.
  if (io_.state() != ServiceState::kRunning || failsafe_.active() || failsafe_.last_command_s() < 0.0) return;
  const double silent_ms = (now_s() - failsafe_.last_command_s()) * 1e3;
  const double deadline_ms = command_input_.watch.deadline_ms();
  if (silent_ms < deadline_ms) return;
  failsafe_.on_deadline_missed(now_s());
  io_.log(LogLevel::kWarn, fmt::format("fail-safe holding: {:.1f} ms without surface_command (deadline {:.1f} ms); "
                                       "holding the last command for {:.1f} ms",
                                       silent_ms, deadline_ms, settings_.failsafe_hold_ms));
  io_.set_state(ServiceState::kFailsafe, "surface_command deadline missed: holding the last command");
  raise(EventId::kFailsafeEntered, Severity::kError, produced_step_, -1,
        fmt::format("no surface_command for {:.1f} ms (deadline {:.1f} ms): holding the last command for {:.1f} "
                    "ms, then slewing to the fail-safe positions",
                    silent_ms, deadline_ms, settings_.failsafe_hold_ms));
  publish_all_health("fail-safe: holding the last command");
}

Clock::duration ActuatorBankNode::step_period() const {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(scenario_.step_s));
}

std::int64_t ActuatorBankNode::clock_step(TimePoint now) const {
  return clock_origin_step_ + static_cast<std::int64_t>((now - clock_origin_) / step_period()) - 1;
}

std::optional<TimePoint> ActuatorBankNode::next_wakeup() const {
  if (lockstep() || !failsafe_.active() || clock_origin_step_ < 0 || clock_step_ + 1 >= scenario_.steps())
    return std::nullopt;
  // clock_step(t) reaches clock_step_ + 1 at origin + (clock_step_ + 2 - origin step) periods.
  return clock_origin_ + (clock_step_ + 2 - clock_origin_step_) * step_period();
}

void ActuatorBankNode::on_wakeup(TimePoint now) {
  if (!next_wakeup()) return;
  const std::int64_t k = std::min(clock_step(now), scenario_.steps() - 1);
  if (k <= clock_step_) return;
  clock_step_ = k;
  const FailsafePhase before = failsafe_.phase();
  failsafe_.update(now_s());
  // Holding: the surfaces stay where the last command put them. Slewing: one actuator step per loop
  // step not yet answered by a command.
  if (failsafe_.drives_surfaces() && k > produced_step_) {
    // The surfaces stood still while holding: slewing starts from now, one step at a time.
    if (before == FailsafePhase::kHolding) actuated_step_ = k - 1;
    SurfaceVector previous;
    for (int i = 0; i < kSurfaces; ++i) previous[i] = bank().channel(i).previous_command();
    const double dt_s = span_dt(k, actuated_step_);
    const SurfaceVector u = failsafe_.command(now_s(), dt_s, previous);
    lineage_.u = u;  // r and v stay those of the last command
    emit(k, u, dt_s, true, now);
  }
  if (before == FailsafePhase::kHolding && failsafe_.drives_surfaces()) report_phase(FailsafePhase::kSlewing, k);
  if (failsafe_.phase() == FailsafePhase::kAtFailsafe && before != FailsafePhase::kAtFailsafe) {
    report_phase(FailsafePhase::kAtFailsafe, k);
  }
}

void ActuatorBankNode::report_phase(FailsafePhase phase, std::int64_t k) {
  const double silent_ms = (now_s() - failsafe_.last_command_s()) * 1e3;
  if (phase == FailsafePhase::kSlewing) {
    io_.log(LogLevel::kWarn, fmt::format("fail-safe slewing: {:.1f} ms without surface_command (deadline {:.1f} ms + "
                                         "hold {:.1f} ms); slewing to the fail-safe positions at the rate limits from "
                                         "step {}",
                                         silent_ms, command_input_.watch.deadline_ms(), settings_.failsafe_hold_ms, k));
    io_.set_state(ServiceState::kFailsafe, "slewing to the fail-safe positions");
    publish_all_health("fail-safe: slewing to the fail-safe position");
  } else if (phase == FailsafePhase::kAtFailsafe) {
    io_.log(LogLevel::kWarn, fmt::format("fail-safe reached: every surface at its fail-safe position at step {}, "
                                         "{:.1f} ms without surface_command",
                                         k, silent_ms));
    io_.set_state(ServiceState::kFailsafe, "every surface at its fail-safe position");
    publish_all_health("fail-safe: at the fail-safe position");
  }
}

void ActuatorBankNode::emit(std::int64_t k, const SurfaceVector& u, double dt_s, bool failsafe, TimePoint received) {
  // Health reports of this step carry its step and time.
  produced_step_ = k;
  produced_t_s_ = step_time(k, scenario_.step_s);
  const bus::SurfaceState s = state_for(k, u, dt_s, lineage_, failsafe);
  actuated_step_ = k;
  publish_state(s);
  io_.output(k, s.sim_time_s, received);
}

void ActuatorBankNode::publish_all_health(const std::string& detail) {
  // Every surface's report, the faulty ones still naming their fault ("healthy" would say otherwise).
  const std::string healthy = "healthy";
  for (int i = 0; i < kSurfaces; ++i) {
    const SurfaceHealth& h = health_[static_cast<std::size_t>(i)];
    if (!h.fault_active || !h.type) {
      publish_surface_health(i, detail);
      continue;
    }
    const std::string fault = fmt::format("fault {} active", fault_type_name(*h.type));
    publish_surface_health(i, detail.rfind(healthy, 0) == 0 ? fault + detail.substr(healthy.size())
                                                            : fmt::format("{} ({})", detail, fault));
  }
}

void ActuatorBankNode::publish_surface_health(int i, const std::string& detail) {
  if (!publish_health) return;
  const auto j = static_cast<std::size_t>(i);
  const SurfaceHealth& s = health_[j];
  bus::SurfaceHealth h;
  h.surface = std::string(kSurfaceNames[j]);
  h.step = produced_step_;
  h.sim_time_s = produced_t_s_;
  h.active_fault = fault_type_msg(s.fault_active ? s.type : std::nullopt);
  h.fault_command_id = s.fault_active ? std::strtoull(s.fault_id.c_str(), nullptr, 10) : 0;
  h.effectiveness = s.effectiveness;
  h.position_fixed = s.position_fixed;
  h.fixed_position_rad = s.position_fixed ? s.fixed_position_rad : 0.0;
  h.failsafe = failsafe_.active();
  h.failsafe_position_rad = failsafe_.failsafe_positions()[i];
  h.position_rad = bank().output()[i];
  h.detail = detail;
  h.last_command_id = last_command_[j];
  h.last_command_refused = refused_[j];
  publish_health(h);
}

}  // namespace fcs::node
