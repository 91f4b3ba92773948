#include "fcs/failsafe.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fcs {

std::string_view failsafe_phase_name(FailsafePhase phase) {
  switch (phase) {
    case FailsafePhase::kNormal:
      return "normal";
    case FailsafePhase::kHolding:
      return "holding";
    case FailsafePhase::kSlewing:
      return "slewing";
    case FailsafePhase::kAtFailsafe:
      return "at_failsafe";
  }
  return "unknown";
}

FailsafeMonitor::FailsafeMonitor(const std::array<SurfaceLimits, kSurfaces>& limits, double hold_s)
    : limits_(limits), hold_s_(hold_s) {
  if (!(hold_s >= 0.0)) throw std::invalid_argument("fail-safe hold time must be >= 0 s");
  for (int i = 0; i < kSurfaces; ++i) {
    const SurfaceLimits& l = limits_[static_cast<std::size_t>(i)];
    if (!(l.rate_limit_rad_s > 0.0)) throw std::invalid_argument("fail-safe needs a positive rate limit per surface");
    // A fail-safe position outside the travel cannot be reached; the surface goes to the nearest end.
    failsafe_rad_[i] = std::clamp(l.failsafe_position_rad, l.position_min_rad, l.position_max_rad);
  }
}

void FailsafeMonitor::enter(FailsafePhase phase, double now_s) {
  phase_ = phase;
  phase_started_s_ = now_s;
}

bool FailsafeMonitor::on_command(const SurfaceVector& u_rad, double now_s) {
  last_command_rad_ = u_rad;
  last_command_s_ = now_s;
  const bool ended_episode = phase_ != FailsafePhase::kNormal;
  enter(FailsafePhase::kNormal, now_s);
  return ended_episode;
}

void FailsafeMonitor::on_deadline_missed(double now_s) {
  if (phase_ == FailsafePhase::kNormal) enter(FailsafePhase::kHolding, now_s);
}

void FailsafeMonitor::update(double now_s) {
  if (phase_ == FailsafePhase::kHolding && now_s - phase_started_s_ >= hold_s_) enter(FailsafePhase::kSlewing, now_s);
}

SurfaceVector FailsafeMonitor::command(double now_s, double dt_s, const SurfaceVector& previous_command_rad) {
  if (!drives_surfaces()) return last_command_rad_;

  // Slewing (or staying there): at most one rate-limit step towards the fail-safe position.
  SurfaceVector u = previous_command_rad;
  bool all_there = true;
  for (int i = 0; i < kSurfaces; ++i) {
    const double max_step = limits_[static_cast<std::size_t>(i)].rate_limit_rad_s * dt_s;
    const double remaining = failsafe_rad_[i] - previous_command_rad[i];
    // Land exactly on the position (prev + remaining can round off it).
    if (std::abs(remaining) <= max_step) {
      u[i] = failsafe_rad_[i];
    } else {
      u[i] = previous_command_rad[i] + (remaining > 0.0 ? max_step : -max_step);
    }
    all_there = all_there && u[i] == failsafe_rad_[i];
  }
  if (phase_ == FailsafePhase::kSlewing && all_there) enter(FailsafePhase::kAtFailsafe, now_s);
  return u;
}

}  // namespace fcs
