#include "fcs/fault_args.hpp"

#include "fcs/node/samples.hpp"
#include "fcs/types.hpp"

#include <algorithm>
#include <chrono>
#include <vector>

namespace fcs::tools {

namespace {

// "bias_deg" -> "--bias-deg" or "'bias_deg'".
std::string arg_name(std::string field, ArgNames names) {
  if (names == ArgNames::kFields) return "'" + field + "'";
  for (char& c : field) c = c == '_' ? '-' : c;
  return "--" + field;
}

std::string surface_names() {
  std::string n;
  for (const auto name : kSurfaceNames) n += (n.empty() ? "" : ", ") + std::string(name);
  return n;
}

std::string type_names() {
  std::string n;
  for (int t = 0; t <= static_cast<int>(FaultType::kOscillation); ++t)
    n += (n.empty() ? "" : ", ") + std::string(fault_type_name(static_cast<FaultType>(t)));
  return n;
}

std::string unknown_surface(const std::string& surface) {
  return "unknown surface '" + surface + "' (the surfaces: " + surface_names() + ")";
}

// The parameters a type takes; one given to a type that does not take it is refused.
void refuse_parameters_not_taken(const FaultArgs& o, FaultType type, ArgNames names) {
  struct Parameter {
    const char* field;
    bool given;
    std::vector<FaultType> takes;
  };
  const Parameter parameters[] = {
      {"angle_deg", o.angle_deg.has_value(), {FaultType::kStuck}},
      {"direction", o.direction_given, {FaultType::kHardover}},
      {"factor", o.factor.has_value(), {FaultType::kLossOfEffectiveness, FaultType::kRateDegradation}},
      {"bias_deg", o.bias_deg.has_value(), {FaultType::kBias}},
      {"growth_deg", o.growth_deg.has_value(), {FaultType::kDeadzoneGrowth, FaultType::kBacklashGrowth}},
      {"amplitude_deg", o.amplitude_deg.has_value(), {FaultType::kOscillation}},
      {"frequency_hz", o.frequency_hz.has_value(), {FaultType::kOscillation}},
      {"mode", o.mode_given, {FaultType::kOscillation}},
  };
  std::string taken;
  for (const Parameter& p : parameters) {
    if (std::find(p.takes.begin(), p.takes.end(), type) != p.takes.end())
      taken += (taken.empty() ? "" : ", ") + arg_name(p.field, names);
  }
  for (const Parameter& p : parameters) {
    if (!p.given || std::find(p.takes.begin(), p.takes.end(), type) != p.takes.end()) continue;
    throw FaultArgsError(arg_name(p.field, names) + " does not apply to a " + fault_type_name(type) + " fault (" +
                         fault_type_name(type) + " takes " + (taken.empty() ? "no parameter" : taken) + ")");
  }
}

}  // namespace

FaultSpec build_fault_spec(const FaultArgs& o, const SurfaceLimits& limits, ArgNames names) {
  const auto type = fault_type_from_name(o.type);
  if (!type) throw FaultArgsError("unknown fault type '" + o.type + "' (the types: " + type_names() + ")");
  refuse_parameters_not_taken(o, *type, names);
  FaultSpec f;
  f.type = *type;
  f.activation_s = o.at_s;
  f.duration_s = o.duration_s;
  const auto need = [&](const std::optional<double>& v, const char* field) {
    if (!v) throw FaultArgsError(std::string(fault_type_name(*type)) + " needs " + arg_name(field, names));
    return *v;
  };
  switch (*type) {
    case FaultType::kStuck:
      if (o.angle_deg) f.angle_rad = *o.angle_deg * kRadPerDeg;
      break;
    case FaultType::kHardover:
      if (o.direction == "latched")
        f.hardover = HardoverDirection::kLatched;
      else if (o.direction == "upper")
        f.hardover = HardoverDirection::kUpper;
      else if (o.direction == "lower")
        f.hardover = HardoverDirection::kLower;
      else
        throw FaultArgsError(arg_name("direction", names) + " must be latched, upper or lower, got '" + o.direction +
                             "'");
      break;
    case FaultType::kFloat:
      break;
    case FaultType::kLossOfEffectiveness:
    case FaultType::kRateDegradation:
      f.factor = need(o.factor, "factor");
      break;
    case FaultType::kBias:
      f.bias_rad = need(o.bias_deg, "bias_deg") * kRadPerDeg;
      break;
    case FaultType::kDeadzoneGrowth:
    case FaultType::kBacklashGrowth:
      f.growth_rad = need(o.growth_deg, "growth_deg") * kRadPerDeg;
      break;
    case FaultType::kOscillation:
      f.amplitude_rad = need(o.amplitude_deg, "amplitude_deg") * kRadPerDeg;
      f.frequency_hz = need(o.frequency_hz, "frequency_hz");
      if (o.mode == "liquid")
        f.oscillation = OscillationMode::kLiquid;
      else if (o.mode == "solid")
        f.oscillation = OscillationMode::kSolid;
      else
        throw FaultArgsError(arg_name("mode", names) + " must be liquid or solid, got '" + o.mode + "'");
      break;
  }
  if (const std::string why = validate_fault(f, limits); !why.empty()) throw FaultArgsError(why);
  return f;
}

bus::FaultCommand inject_command(const FaultArgs& args, const std::array<SurfaceLimits, kSurfaces>& limits,
                                 std::uint64_t command_id, ArgNames names) {
  const int i = surface_index(args.surface);
  if (i < 0) throw FaultArgsError(unknown_surface(args.surface));
  FaultSpec f = build_fault_spec(args, limits[static_cast<std::size_t>(i)], names);
  f.id = std::to_string(command_id);
  return node::fault_command_sample(args.surface, command_id, false, f);
}

std::vector<bus::FaultCommand> clear_commands(const std::string& surface, bool all, std::uint64_t first_id) {
  std::vector<bus::FaultCommand> commands;
  for (int i = 0; i < kSurfaces; ++i) {
    const std::string name(kSurfaceNames[static_cast<std::size_t>(i)]);
    if (!all && name != surface) continue;
    commands.push_back(node::fault_command_sample(name, first_id + static_cast<std::uint64_t>(i), true, FaultSpec{}));
  }
  if (commands.empty()) throw FaultArgsError(unknown_surface(surface));
  return commands;
}

std::uint64_t new_command_id() {
  return static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
}

}  // namespace fcs::tools
