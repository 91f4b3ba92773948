// The actuator_bank fail-safe when surface commands stop (SPEC §9):
//   normal --command deadline missed--> holding --hold elapsed--> slewing --all there--> at_failsafe
//   holding | slewing | at_failsafe --valid command--> normal
// Holding leaves the surfaces where the last command drove them (a late command is still taken as
// it comes); slewing then drives each surface's command to its fail-safe position at its rate limit.
// Pure: the caller passes the time (s, on any monotonic clock) and the step dt; the transport
// decides when a deadline was missed.
#pragma once

#include "fcs/model.hpp"
#include "fcs/types.hpp"

#include <array>
#include <string_view>

namespace fcs {

enum class FailsafePhase { kNormal, kHolding, kSlewing, kAtFailsafe };

std::string_view failsafe_phase_name(FailsafePhase phase);

class FailsafeMonitor {
 public:
  // hold_s: how long the last command is held after the deadline miss before slewing starts.
  FailsafeMonitor(const std::array<SurfaceLimits, kSurfaces>& limits, double hold_s);

  // A valid command arrived at now_s; it is remembered as the command to hold. Returns true when
  // this ends a fail-safe episode (the phase was not normal).
  bool on_command(const SurfaceVector& u_rad, double now_s);

  // The command stream missed its deadline at now_s. Starts holding when normal; no effect otherwise.
  void on_deadline_missed(double now_s);

  // Advances holding -> slewing once hold_s has elapsed since the deadline miss.
  void update(double now_s);

  // True while the fail-safe, not the command stream, drives the surfaces (slewing, at_failsafe).
  bool drives_surfaces() const { return phase_ == FailsafePhase::kSlewing || phase_ == FailsafePhase::kAtFailsafe; }

  // While it drives the surfaces: the command for the next actuator step of dt_s, one rate-limit
  // step from previous_command_rad (the chain's last rate-limited, clipped command) towards the
  // fail-safe positions; slewing -> at_failsafe once every command sits there (at time now_s).
  // Otherwise: the last command.
  SurfaceVector command(double now_s, double dt_s, const SurfaceVector& previous_command_rad);

  FailsafePhase phase() const { return phase_; }
  bool active() const { return phase_ != FailsafePhase::kNormal; }
  // When the current phase began (s, caller's clock); for the normal phase, the last command.
  double phase_started_s() const { return phase_started_s_; }
  // When the last valid command arrived (s); negative before the first.
  double last_command_s() const { return last_command_s_; }
  const SurfaceVector& last_command() const { return last_command_rad_; }
  // Fail-safe positions, clipped to the position limits.
  const SurfaceVector& failsafe_positions() const { return failsafe_rad_; }
  double hold_s() const { return hold_s_; }

 private:
  void enter(FailsafePhase phase, double now_s);

  std::array<SurfaceLimits, kSurfaces> limits_;
  double hold_s_;
  SurfaceVector failsafe_rad_;
  SurfaceVector last_command_rad_ = SurfaceVector::Zero();
  double last_command_s_ = -1.0;
  FailsafePhase phase_ = FailsafePhase::kNormal;
  double phase_started_s_ = 0.0;
};

}  // namespace fcs
