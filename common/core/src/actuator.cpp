#include "fcs/actuator.hpp"

#include <algorithm>
#include <cmath>

namespace fcs {

double dead_zone(double u, double slope, double z_right, double z_left) {
  // eq. 7
  if (u >= z_right) return slope * (u - z_right);
  if (u <= -z_left) return slope * (u + z_left);
  return 0.0;
}

double command_holding(const ActuatorPreset& preset, double gamma_rad) {
  const double u = gamma_rad / preset.slope;
  switch (preset.kind) {
    case NonlinearityKind::kDeadZone:
      if (gamma_rad > 0.0) return u + preset.deadzone_right_rad;
      if (gamma_rad < 0.0) return u - preset.deadzone_left_rad;
      return 0.0;
    case NonlinearityKind::kBacklash:
      // The output holds for any u in [gamma/phi + Z_l, gamma/phi + Z_r] (Z_l < 0 < Z_r).
      return u + 0.5 * (preset.backlash_right_rad + preset.backlash_left_rad);
    case NonlinearityKind::kNone:
      break;
  }
  return u;
}

double Backlash::step(double u, double z_right, double z_left) {
  // eq. 10: the output is dragged up by phi (u - Z_r), down by phi (u - Z_l), and holds between.
  const double pushed_up = slope_ * (u - z_right);
  const double pushed_down = slope_ * (u - z_left);
  if (pushed_up > output_) {
    output_ = pushed_up;
  } else if (pushed_down < output_) {
    output_ = pushed_down;
  }
  return output_;
}

ActuatorChannel::ActuatorChannel(const SurfaceLimits& limits, const ActuatorPreset& preset)
    : limits_(limits),
      preset_(preset),
      backlash_(preset.slope, preset.backlash_right_rad, preset.backlash_left_rad, preset.backlash_initial_output_rad) {
  if (preset.kind == NonlinearityKind::kBacklash) output_ = preset.backlash_initial_output_rad;
}

double ActuatorChannel::nonlinearity(double u, const NonlinearityGrowth& growth) {
  const NonlinearityKind kind = growth.kind == NonlinearityKind::kNone ? preset_.kind : growth.kind;
  const bool own = kind == preset_.kind;  // widening the preset's own nonlinearity, or a new one
  double out = 0.0;
  switch (kind) {
    case NonlinearityKind::kDeadZone:
      out = dead_zone(u, preset_.slope, (own ? preset_.deadzone_right_rad : 0.0) + growth.width_rad,
                      (own ? preset_.deadzone_left_rad : 0.0) + growth.width_rad);
      break;
    case NonlinearityKind::kBacklash:
      return backlash_.step(u, (own ? preset_.backlash_right_rad : 0.0) + growth.width_rad,
                            (own ? preset_.backlash_left_rad : 0.0) - growth.width_rad);
    case NonlinearityKind::kNone:
      out = preset_.slope * u;  // eq. 6 with epsilon = 0
      break;
  }
  // Keeps the backlash memory where the surface is, so a backlash that appears later starts from here.
  backlash_.reset(out);
  return out;
}

void ActuatorChannel::start_at_rest(double u_rad) {
  const double lo = limits_.position_min_rad, hi = limits_.position_max_rad;
  u_prev_ = std::clamp(u_rad, lo, hi);
  double out = 0.0;
  switch (preset_.kind) {
    case NonlinearityKind::kDeadZone:
      out = dead_zone(u_prev_, preset_.slope, preset_.deadzone_right_rad, preset_.deadzone_left_rad);
      break;
    case NonlinearityKind::kBacklash:
      // At rest inside the gap around u: the middle of what u can hold.
      out = preset_.slope * (u_prev_ - 0.5 * (preset_.backlash_right_rad + preset_.backlash_left_rad));
      break;
    case NonlinearityKind::kNone:
      out = preset_.slope * u_prev_;
      break;
  }
  output_ = std::clamp(out, lo, hi);
  backlash_.reset(output_);
}

ActuatorStepReport ActuatorChannel::step(double u_rad, double t_s, double dt_s) {
  ActuatorStepReport rep;
  FaultContext ctx{t_s, dt_s, &limits_, u_prev_, output_};
  const double lo = limits_.position_min_rad, hi = limits_.position_max_rad;

  // 1. command-replacing faults
  double u = fault_ ? fault_->on_command(u_rad, ctx) : u_rad;
  // 2. rate limit around the previous command
  const double rho = limits_.rate_limit_rad_s * (fault_ ? fault_->rate_limit_scale(ctx) : 1.0);
  const double step_max = rho * dt_s;
  const double rate_limited = std::clamp(u, u_prev_ - step_max, u_prev_ + step_max);
  rep.rate_limited = rate_limited != u;
  // 3. position clip
  const double clipped = std::clamp(rate_limited, lo, hi);
  rep.position_limited = clipped != rate_limited;
  u_prev_ = clipped;
  rep.command_rad = clipped;
  // 4. input nonlinearity, 5. clip gamma
  const double raw = nonlinearity(clipped, fault_ ? fault_->nonlinearity_growth(ctx) : NonlinearityGrowth{});
  double gamma = std::clamp(raw, lo, hi);
  rep.position_limited = rep.position_limited || gamma != raw;
  // 6. output faults
  if (fault_) gamma = fault_->on_output(gamma, ctx);
  // 7. optional first-order lag (exact discretisation of tau y' = gamma - y, gamma held)
  if (preset_.lag_time_constant_s > 0.0) {
    const double a = std::exp(-dt_s / preset_.lag_time_constant_s);
    output_ = a * output_ + (1.0 - a) * gamma;
  } else {
    output_ = gamma;
  }
  rep.output_rad = output_;
  return rep;
}

namespace {
std::array<ActuatorChannel, kSurfaces> make_channels(const std::array<SurfaceLimits, kSurfaces>& limits,
                                                     const ActuatorPreset& preset) {
  return {ActuatorChannel(limits[0], preset), ActuatorChannel(limits[1], preset), ActuatorChannel(limits[2], preset),
          ActuatorChannel(limits[3], preset), ActuatorChannel(limits[4], preset)};
}
}  // namespace

ActuatorBank::ActuatorBank(const std::array<SurfaceLimits, kSurfaces>& limits, const ActuatorPreset& preset)
    : channels_(make_channels(limits, preset)) {}

SurfaceVector ActuatorBank::step(const SurfaceVector& u, double t_s, double dt_s,
                                 std::array<ActuatorStepReport, kSurfaces>* reports) {
  SurfaceVector gamma;
  for (int i = 0; i < kSurfaces; ++i) {
    const ActuatorStepReport rep = channels_[static_cast<std::size_t>(i)].step(u[i], t_s, dt_s);
    gamma[i] = rep.output_rad;
    if (reports) (*reports)[static_cast<std::size_t>(i)] = rep;
  }
  return gamma;
}

SurfaceVector ActuatorBank::output() const {
  SurfaceVector g;
  for (int i = 0; i < kSurfaces; ++i) g[i] = channels_[static_cast<std::size_t>(i)].output();
  return g;
}

}  // namespace fcs
