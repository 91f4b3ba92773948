#include "fcs/bridge/fault_json.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace fcs::bridge {

namespace {

using nlohmann::json;
using tools::FaultArgsError;

std::string kind_of(const json& v) {
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number()) return "a number";
  if (v.is_null()) return "null";
  if (v.is_array()) return "an array";
  return "an object";
}

std::string text_field(const json& j, const char* key) {
  const json& v = j.at(key);
  if (!v.is_string()) throw FaultArgsError(std::string("'") + key + "' must be a string, got " + kind_of(v));
  return v.get<std::string>();
}

double number_field(const json& j, const char* key) {
  const json& v = j.at(key);
  if (!v.is_number()) throw FaultArgsError(std::string("'") + key + "' must be a number, got " + kind_of(v));
  return v.get<double>();
}

}  // namespace

std::vector<bus::FaultCommand> fault_commands_of_json(std::string_view text,
                                                      const std::array<SurfaceLimits, kSurfaces>& limits,
                                                      std::uint64_t command_id) {
  const json j = json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded()) throw FaultArgsError("the fault command is not JSON");
  if (!j.is_object()) throw FaultArgsError("the fault command must be a JSON object, got " + kind_of(j));
  static const char* const kNumbers[] = {"angle_deg",     "factor",       "bias_deg", "growth_deg",
                                         "amplitude_deg", "frequency_hz", "at_s",     "duration_s"};
  for (const auto& [key, value] : j.items()) {
    bool known = key == "surface" || key == "type" || key == "direction" || key == "mode";
    for (const char* n : kNumbers) known = known || key == n;
    if (!known) throw FaultArgsError("unknown field '" + key + "' in the fault command");
  }
  if (!j.contains("surface")) throw FaultArgsError("the fault command needs 'surface'");
  if (!j.contains("type")) throw FaultArgsError("the fault command needs 'type'");
  tools::FaultArgs a;
  a.surface = text_field(j, "surface");
  a.type = text_field(j, "type");
  if (a.type == "none") {
    for (const auto& [key, value] : j.items()) {
      if (key != "surface" && key != "type") throw FaultArgsError("clearing (type 'none') takes no '" + key + "'");
    }
    return tools::clear_commands(a.surface, a.surface == "all", command_id);
  }
  const auto optional_number = [&](const char* key) -> std::optional<double> {
    if (!j.contains(key)) return std::nullopt;
    return number_field(j, key);
  };
  a.angle_deg = optional_number("angle_deg");
  a.factor = optional_number("factor");
  a.bias_deg = optional_number("bias_deg");
  a.growth_deg = optional_number("growth_deg");
  a.amplitude_deg = optional_number("amplitude_deg");
  a.frequency_hz = optional_number("frequency_hz");
  if (j.contains("at_s")) a.at_s = number_field(j, "at_s");
  if (j.contains("duration_s")) a.duration_s = number_field(j, "duration_s");
  if (j.contains("direction")) a.direction = text_field(j, "direction");
  if (j.contains("mode")) a.mode = text_field(j, "mode");
  a.direction_given = j.contains("direction");
  a.mode_given = j.contains("mode");
  return {tools::inject_command(a, limits, command_id, tools::ArgNames::kFields)};
}

}  // namespace fcs::bridge
