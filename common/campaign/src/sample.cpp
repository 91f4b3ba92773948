#include "fcs/campaign/sample.hpp"

#include "fcs/campaign/random.hpp"
#include "fcs/fault.hpp"

#include <charconv>
#include <cstdio>
#include <optional>
#include <stdexcept>

namespace fcs::campaign {

namespace {

Value draw(const Distribution& d, RandomStream& r) {
  Value v;
  if (d.of_names) {
    v.kind = Value::Kind::kName;
    v.name = d.names[d.kind == DistributionKind::kFixed ? 0 : draw_choice(r, d.weights)];
    return v;
  }
  v.kind = Value::Kind::kNumber;
  switch (d.kind) {
    case DistributionKind::kFixed:
      v.number = d.min;
      break;
    case DistributionKind::kUniform:
      v.number = draw_uniform(r, d.min, d.max);
      break;
    case DistributionKind::kNormal:
      v.number = draw_truncated_normal(r, d.mean, d.sigma, d.min, d.max);
      break;
    case DistributionKind::kChoice:
      v.number = d.values[draw_choice(r, d.weights)];
      break;
  }
  return v;
}

// The fields of one drawn fault.
struct DrawnFault {
  int surface = 0;
  FaultType type = FaultType::kStuck;
  double at_s = 0.0;
  std::optional<double> duration_s, angle_deg, factor, bias_deg, growth_deg, amplitude_deg, frequency_hz;
  std::string direction = "latched", mode = "liquid";
};

// Writes one drawn number where parameter `p` lands in `s` (the reference steps apart, in
// `reference`): degrees times kRadPerDeg, scales multiplied out of the base scenario's value.
void set_scenario_value(const Campaign& c, const Parameter& p, double x, Scenario& s,
                        std::vector<ReferenceStep>& reference) {
  AircraftModel& a = s.aircraft;
  ActuatorPreset& act = s.actuator;
  const auto col = static_cast<std::size_t>(p.col);
  switch (p.target) {
    case Target::kZGammaEntry:
      a.Z_gamma(p.row, p.col) = x;
      break;
    case Target::kZGammaEntryScale:
      a.Z_gamma(p.row, p.col) = c.base.aircraft.Z_gamma(p.row, p.col) * x;
      break;
    case Target::kZGammaRowScale:
      for (int j = 0; j < kSurfaces; ++j) a.Z_gamma(p.row, j) = c.base.aircraft.Z_gamma(p.row, j) * x;
      break;
    case Target::kFDeltaGain:
      a.f_delta_gain = x;
      break;
    case Target::kFDeltaYawFactor:
      a.f_delta_yaw_factor = x;
      break;
    case Target::kDisturbanceGain:
      a.disturbance_gain_rad = x;
      break;
    case Target::kDisturbanceWeight:
      a.disturbance_weights[p.col] = x;
      break;
    case Target::kRateLimit:
      a.limits[col].rate_limit_rad_s = x * kRadPerDeg;
      break;
    case Target::kPositionMin:
      a.limits[col].position_min_rad = x * kRadPerDeg;
      break;
    case Target::kPositionMax:
      a.limits[col].position_max_rad = x * kRadPerDeg;
      break;
    case Target::kSlope:
      act.slope = x;
      break;
    case Target::kDeadZoneWidth:
      act.deadzone_right_rad = act.deadzone_left_rad = x;
      break;
    case Target::kDeadZoneRight:
      act.deadzone_right_rad = x;
      break;
    case Target::kDeadZoneLeft:
      act.deadzone_left_rad = x;
      break;
    case Target::kBacklashGap:
      act.backlash_right_rad = x;
      act.backlash_left_rad = -x;
      break;
    case Target::kBacklashRight:
      act.backlash_right_rad = x;
      break;
    case Target::kBacklashLeft:
      act.backlash_left_rad = x;
      break;
    case Target::kInitialState:
      s.initial_state[p.row] = x * kRadPerDeg;
      break;
    case Target::kReferenceValue:
      reference[static_cast<std::size_t>(p.row)].value = x * kRadPerDeg;
      break;
    case Target::kFault:  // a field of a drawn fault: set_fault_field()
      break;
  }
}

// Writes one drawn value into the fault it belongs to.
void set_fault_field(FaultField field, const Value& val, DrawnFault& f) {
  const double x = val.number;
  switch (field) {
    case FaultField::kSurface:
      f.surface = surface_index(val.name);
      break;
    case FaultField::kType:
      f.type = *fault_type_from_name(val.name);
      break;
    case FaultField::kAtS:
      f.at_s = x;
      break;
    case FaultField::kDurationS:
      f.duration_s = x;
      break;
    case FaultField::kAngleDeg:
      f.angle_deg = x;
      break;
    case FaultField::kDirection:
      f.direction = val.name;
      break;
    case FaultField::kFactor:
      f.factor = x;
      break;
    case FaultField::kBiasDeg:
      f.bias_deg = x;
      break;
    case FaultField::kGrowthDeg:
      f.growth_deg = x;
      break;
    case FaultField::kAmplitudeDeg:
      f.amplitude_deg = x;
      break;
    case FaultField::kFrequencyHz:
      f.frequency_hz = x;
      break;
    case FaultField::kMode:
      f.mode = val.name;
      break;
  }
}

// The k-th drawn fault as the core schedules it; std::invalid_argument when validate_fault refuses
// it against the dispersed aircraft's limits.
ScheduledFault scheduled_fault(const DrawnFault& f, std::size_t k, const AircraftModel& a) {
  ScheduledFault sf;
  sf.surface = f.surface;
  FaultSpec& spec = sf.spec;
  spec.type = f.type;
  spec.id = "campaign-fault-" + std::to_string(k);
  spec.activation_s = f.at_s;
  spec.duration_s = f.duration_s.value_or(0.0);
  if (f.angle_deg) spec.angle_rad = *f.angle_deg * kRadPerDeg;
  spec.hardover = f.direction == "upper"   ? HardoverDirection::kUpper
                  : f.direction == "lower" ? HardoverDirection::kLower
                                           : HardoverDirection::kLatched;
  if (f.factor) spec.factor = *f.factor;
  if (f.bias_deg) spec.bias_rad = *f.bias_deg * kRadPerDeg;
  if (f.growth_deg) spec.growth_rad = *f.growth_deg * kRadPerDeg;
  if (f.amplitude_deg) spec.amplitude_rad = *f.amplitude_deg * kRadPerDeg;
  if (f.frequency_hz) spec.frequency_hz = *f.frequency_hz;
  spec.oscillation = f.mode == "solid" ? OscillationMode::kSolid : OscillationMode::kLiquid;
  const std::string why = validate_fault(spec, a.limits[static_cast<std::size_t>(f.surface)]);
  if (!why.empty()) {
    throw std::invalid_argument("faults[" + std::to_string(k) + "]: " + why + " (surface " +
                                std::string(kSurfaceNames[static_cast<std::size_t>(f.surface)]) + ")");
  }
  return sf;
}

}  // namespace

std::string format_number(double v) {
  char buf[40];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string format_value(const Value& v) {
  switch (v.kind) {
    case Value::Kind::kNone:
      return "";
    case Value::Kind::kNumber:
      return format_number(v.number);
    case Value::Kind::kName:
      return v.name;
  }
  return "";
}

std::string run_label(std::int64_t run) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "run-%06lld", static_cast<long long>(run));
  return buf;
}

std::string run_scenario_name(const Campaign& c, std::int64_t run, std::size_t variant) {
  return c.name + "-" + run_label(run) + "-" + c.variants[variant].name;
}

Sample draw_sample(const Campaign& c, std::uint64_t seed, std::int64_t run) {
  Sample s;
  s.seed = seed;
  s.run = run;
  s.values.reserve(c.parameters.size());
  for (const Parameter& p : c.parameters) {
    RandomStream stream(seed, run, p.name);
    s.values.push_back(draw(p.distribution, stream));
  }
  // A fault's magnitudes count only for the type drawn.
  std::vector<std::optional<FaultType>> types(static_cast<std::size_t>(c.fault_count));
  for (std::size_t i = 0; i < c.parameters.size(); ++i) {
    const Parameter& p = c.parameters[i];
    if (p.target == Target::kFault && p.fault_field == FaultField::kType) {
      types[static_cast<std::size_t>(p.row)] = fault_type_from_name(s.values[i].name);
    }
  }
  for (std::size_t i = 0; i < c.parameters.size(); ++i) {
    const Parameter& p = c.parameters[i];
    if (p.target != Target::kFault) continue;
    const auto& type = types[static_cast<std::size_t>(p.row)];
    if (type && !fault_field_applies(p.fault_field, *type)) s.values[i] = Value{};
  }
  return s;
}

Scenario scenario_for(const Campaign& c, const Sample& sample, std::size_t variant) {
  if (sample.values.size() != c.parameters.size())
    throw std::invalid_argument("sample does not match the campaign's parameters");
  const Variant& v = c.variants.at(variant);
  Scenario s = c.base;
  s.name = run_scenario_name(c, sample.run, variant);
  if (c.duration_s) s.duration_s = *c.duration_s;
  s.controller = v.controller_config;
  s.allocator = v.allocator_config;
  std::vector<ReferenceStep> reference = s.reference.steps();
  std::vector<DrawnFault> faults(static_cast<std::size_t>(c.fault_count));
  for (std::size_t i = 0; i < c.parameters.size(); ++i) {
    const Parameter& p = c.parameters[i];
    const Value& val = sample.values[i];
    if (p.target != Target::kFault) {
      set_scenario_value(c, p, val.number, s, reference);
    } else if (val.kind != Value::Kind::kNone) {
      set_fault_field(p.fault_field, val, faults[static_cast<std::size_t>(p.row)]);
    }
  }
  s.reference = ReferenceProfile(std::move(reference));
  for (std::size_t k = 0; k < faults.size(); ++k) s.faults.push_back(scheduled_fault(faults[k], k, s.aircraft));
  return s;
}

}  // namespace fcs::campaign
