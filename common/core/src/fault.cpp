#include "fcs/fault.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace fcs {

namespace {
struct TypeName {
  FaultType type;
  const char* name;
};
constexpr TypeName kTypeNames[] = {
    {FaultType::kStuck, "stuck"},
    {FaultType::kHardover, "hardover"},
    {FaultType::kFloat, "float"},
    {FaultType::kLossOfEffectiveness, "loss_of_effectiveness"},
    {FaultType::kBias, "bias"},
    {FaultType::kRateDegradation, "rate_degradation"},
    {FaultType::kDeadzoneGrowth, "deadzone_growth"},
    {FaultType::kBacklashGrowth, "backlash_growth"},
    {FaultType::kOscillation, "oscillation"},
};

std::string deg(double rad) { return std::to_string(rad * kDegPerRad) + " deg"; }
}  // namespace

const char* fault_type_name(FaultType t) {
  for (const auto& tn : kTypeNames)
    if (tn.type == t) return tn.name;
  return "unknown";
}

std::optional<FaultType> fault_type_from_name(const std::string& name) {
  for (const auto& tn : kTypeNames)
    if (name == tn.name) return tn.type;
  return std::nullopt;
}

std::string validate_fault(const FaultSpec& f, const SurfaceLimits& l) {
  if (!std::isfinite(f.activation_s) || f.activation_s < 0.0) return "activation time must be a finite time >= 0 s";
  if (!std::isfinite(f.duration_s) || f.duration_s < 0.0)
    return "duration must be a finite time >= 0 s (0: until cleared)";
  switch (f.type) {
    case FaultType::kStuck:
      if (f.angle_rad) {
        if (!std::isfinite(*f.angle_rad)) return "stuck angle is not a finite number";
        if (*f.angle_rad < l.position_min_rad || *f.angle_rad > l.position_max_rad) {
          return "stuck angle " + deg(*f.angle_rad) + " is outside the surface's limits [" + deg(l.position_min_rad) +
                 ", " + deg(l.position_max_rad) + "]";
        }
      }
      break;
    case FaultType::kHardover:
    case FaultType::kFloat:
      break;
    case FaultType::kLossOfEffectiveness:
      if (!std::isfinite(f.factor) || f.factor < 0.0 || f.factor > 1.0) {
        return "loss_of_effectiveness factor must be in [0, 1], got " + std::to_string(f.factor);
      }
      break;
    case FaultType::kBias: {
      const double span = l.position_max_rad - l.position_min_rad;
      if (!std::isfinite(f.bias_rad)) return "bias is not a finite number";
      if (std::abs(f.bias_rad) > span)
        return "bias " + deg(f.bias_rad) + " is larger than the surface's travel " + deg(span);
      break;
    }
    case FaultType::kRateDegradation:
      if (!std::isfinite(f.factor) || f.factor <= 0.0 || f.factor > 1.0) {
        return "rate_degradation factor must be in (0, 1], got " + std::to_string(f.factor);
      }
      break;
    case FaultType::kDeadzoneGrowth:
    case FaultType::kBacklashGrowth: {
      const double span = l.position_max_rad - l.position_min_rad;
      if (!std::isfinite(f.growth_rad) || f.growth_rad < 0.0 || f.growth_rad > span) {
        return "growth must be a width in [0, " + deg(span) + "], got " + std::to_string(f.growth_rad) + " rad";
      }
      break;
    }
    case FaultType::kOscillation:
      if (!std::isfinite(f.amplitude_rad) || f.amplitude_rad < 0.0 ||
          f.amplitude_rad > l.position_max_rad - l.position_min_rad) {
        return "oscillation amplitude must be in [0, surface travel], got " + std::to_string(f.amplitude_rad) + " rad";
      }
      if (!std::isfinite(f.frequency_hz) || f.frequency_hz <= 0.0) {
        return "oscillation frequency must be > 0 Hz, got " + std::to_string(f.frequency_hz);
      }
      break;
  }
  return {};
}

SurfaceFault::SurfaceFault(const FaultSpec& spec, const SurfaceLimits& limits) : spec_(spec), limits_(limits) {
  const std::string why = validate_fault(spec, limits);
  if (!why.empty()) throw std::invalid_argument(why);
}

bool SurfaceFault::active_at(double t_s) const {
  if (t_s < spec_.activation_s) return false;
  return spec_.duration_s <= 0.0 || t_s < spec_.activation_s + spec_.duration_s;
}

double SurfaceFault::on_command(double u_rad, const FaultContext& ctx) {
  if (!active_at(ctx.t_s)) {
    if (spec_.type == FaultType::kHardover) latched_.reset();  // a later activation latches afresh
    return u_rad;
  }
  if (spec_.type != FaultType::kHardover) return u_rad;
  if (!latched_) {
    const bool up =
        spec_.hardover == HardoverDirection::kUpper || (spec_.hardover == HardoverDirection::kLatched && u_rad >= 0.0);
    latched_ = up ? limits_.position_max_rad : limits_.position_min_rad;
  }
  return *latched_;  // the rate limit (step 2) makes it slew there
}

double SurfaceFault::rate_limit_scale(const FaultContext& ctx) {
  return spec_.type == FaultType::kRateDegradation && active_at(ctx.t_s) ? spec_.factor : 1.0;
}

NonlinearityGrowth SurfaceFault::nonlinearity_growth(const FaultContext& ctx) {
  if (!active_at(ctx.t_s)) return {};
  if (spec_.type == FaultType::kDeadzoneGrowth) return {NonlinearityKind::kDeadZone, spec_.growth_rad};
  if (spec_.type == FaultType::kBacklashGrowth) return {NonlinearityKind::kBacklash, spec_.growth_rad};
  return {};
}

double SurfaceFault::on_output(double gamma_rad, const FaultContext& ctx) {
  if (!active_at(ctx.t_s)) {
    if (spec_.type == FaultType::kStuck) latched_.reset();
    return gamma_rad;
  }
  switch (spec_.type) {
    case FaultType::kStuck:
      // Frozen at the position the surface had when the fault struck, or at the given angle.
      if (!latched_) latched_ = spec_.angle_rad ? *spec_.angle_rad : ctx.previous_output_rad;
      return *latched_;
    case FaultType::kFloat:
      return 0.0;
    case FaultType::kLossOfEffectiveness:
      return spec_.factor * gamma_rad;
    case FaultType::kBias:
      return gamma_rad + spec_.bias_rad;
    case FaultType::kOscillation: {
      const double s = spec_.amplitude_rad * std::sin(2.0 * kPi * spec_.frequency_hz * (ctx.t_s - spec_.activation_s));
      return spec_.oscillation == OscillationMode::kSolid ? s : gamma_rad + s;
    }
    case FaultType::kHardover:
    case FaultType::kRateDegradation:
    case FaultType::kDeadzoneGrowth:
    case FaultType::kBacklashGrowth:
      break;
  }
  return gamma_rad;
}

SurfaceHealth SurfaceFault::health(double t_s) const {
  SurfaceHealth h;
  if (!active_at(t_s)) return h;
  h.fault_active = true;
  h.type = spec_.type;
  h.fault_id = spec_.id;
  switch (spec_.type) {
    case FaultType::kFloat:
      h.effectiveness = 0.0;
      break;
    case FaultType::kLossOfEffectiveness:
      h.effectiveness = spec_.factor;
      break;
    case FaultType::kStuck:
    case FaultType::kHardover:
      h.position_fixed = true;
      h.fixed_position_rad = latched_ ? *latched_ : (spec_.angle_rad ? *spec_.angle_rad : 0.0);
      break;
    default:
      break;
  }
  return h;
}

void inject_fault(ActuatorBank& bank, int surface, const FaultSpec& spec) {
  ActuatorChannel& ch = bank.channel(surface);
  ch.set_fault_stage(std::make_unique<SurfaceFault>(spec, ch.limits()));
}

void clear_fault(ActuatorBank& bank, int surface) { bank.channel(surface).clear_fault(); }

const SurfaceFault* installed_fault(const ActuatorBank& bank, int surface) {
  return dynamic_cast<const SurfaceFault*>(bank.channel(surface).fault_stage());
}

void ActuatorStage::schedule_fault(int surface, const FaultSpec& spec) {
  if (surface < 0 || surface >= kSurfaces)
    throw std::invalid_argument("no surface with index " + std::to_string(surface));
  const std::string why = validate_fault(spec, bank_.channel(surface).limits());
  if (!why.empty()) throw std::invalid_argument(why);
  pending_.push_back({surface, spec});
}

void ActuatorStage::clear_faults(int surface) {
  clear_fault(bank_, surface);
  pending_.erase(
      std::remove_if(pending_.begin(), pending_.end(), [&](const Pending& p) { return p.surface == surface; }),
      pending_.end());
}

SurfaceVector ActuatorStage::step(const SurfaceVector& u, double t_s, double dt_s,
                                  std::array<ActuatorStepReport, kSurfaces>* reports) {
  if (!pending_.empty()) {
    for (auto it = pending_.begin(); it != pending_.end();) {
      if (it->spec.activation_s <= t_s) {
        inject_fault(bank_, it->surface, it->spec);
        it = pending_.erase(it);
      } else {
        ++it;
      }
    }
  }
  return bank_.step(u, t_s, dt_s, reports);
}

SurfaceHealth surface_health(const ActuatorBank& bank, int surface, double t_s) {
  const SurfaceFault* f = installed_fault(bank, surface);
  if (!f) return {};
  SurfaceHealth h = f->health(t_s);
  // A stuck or hard-over surface is where it is now; the allocator moves that contribution to the right-hand side.
  if (h.position_fixed) h.fixed_position_rad = bank.channel(surface).output();
  return h;
}

}  // namespace fcs
