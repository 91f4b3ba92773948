#include "fcs/campaign/scenario_tree.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace fcs::campaign {

namespace {

namespace fs = std::filesystem;

void write_yaml(const fs::path& file, const YAML::Node& node, const std::string& header) {
  YAML::Emitter out;
  out << node;
  if (!out.good()) throw std::runtime_error("cannot write " + file.string() + ": " + out.GetLastError());
  std::ofstream f(file, std::ios::binary | std::ios::trunc);
  f << header << out.c_str() << "\n";
  if (!f.flush()) throw std::runtime_error("write to " + file.string() + " failed");
}

void copy_verbatim(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  if (ec) throw std::runtime_error("cannot copy " + from.string() + " to " + to.string() + ": " + ec.message());
}

const char* const kInitialStateKeys[kStates] = {"alpha_deg", "beta_deg", "p_deg_s", "q_deg_s", "r_deg_s"};

}  // namespace

std::string write_scenario_tree(const Campaign& c, const Sample& sample, std::size_t variant, const std::string& dir) {
  const Scenario s = scenario_for(c, sample, variant);  // the values as flown
  const Variant& v = c.variants.at(variant);
  const fs::path root(dir);
  for (const char* kind : {"scenarios", "aircraft", "actuators", "controllers", "allocators"}) {
    std::error_code ec;
    fs::create_directories(root / kind, ec);
    if (ec) throw std::runtime_error("cannot create " + (root / kind).string() + ": " + ec.message());
  }

  YAML::Node scenario = YAML::LoadFile(c.base_scenario_file);
  YAML::Node aircraft = YAML::LoadFile(c.aircraft_file);
  YAML::Node actuator = YAML::LoadFile(c.actuator_file);
  const std::string aircraft_name = scenario["aircraft"].Scalar();
  const std::string actuator_name = scenario["actuator"].Scalar();
  bool aircraft_changed = false, actuator_changed = false;

  const std::string what = "run " + std::to_string(sample.run) + " of campaign " + c.name + " (seed " +
                           std::to_string(sample.seed) + "), variant " + v.name;
  scenario["name"] = s.name;
  scenario["description"] = what + ", written by fcs-campaign";
  scenario["controller"] = v.controller;
  scenario["allocator"] = v.allocator;
  scenario["reconfiguration"] = v.reconfiguration;
  if (c.duration_s) scenario["duration_s"] = format_number(*c.duration_s);

  std::vector<YAML::Node> faults(static_cast<std::size_t>(c.fault_count));
  for (std::size_t i = 0; i < c.parameters.size(); ++i) {
    const Parameter& p = c.parameters[i];
    const Value& val = sample.values[i];
    const std::string surface(kSurfaceNames[static_cast<std::size_t>(p.col)]);
    auto z_entry = [&](int row, int col) {
      aircraft["Z_gamma_si"][static_cast<std::size_t>(row)][static_cast<std::size_t>(col)] =
          format_number(s.aircraft.Z_gamma(row, col));
      aircraft_changed = true;
    };
    auto air = [&](const char* section, const char* key, double value) {
      aircraft[section][key] = format_number(value);
      aircraft_changed = true;
    };
    auto act = [&](const char* key, double value) {
      actuator[key] = format_number(value);
      actuator_changed = true;
    };
    switch (p.target) {
      case Target::kZGammaEntry:
      case Target::kZGammaEntryScale:
        z_entry(p.row, p.col);
        break;
      case Target::kZGammaRowScale:
        for (int j = 0; j < kSurfaces; ++j) z_entry(p.row, j);
        break;
      case Target::kFDeltaGain:
        air("uncertainty_f_delta", "gain", s.aircraft.f_delta_gain);
        break;
      case Target::kFDeltaYawFactor:
        air("uncertainty_f_delta", "yaw_factor", s.aircraft.f_delta_yaw_factor);
        break;
      case Target::kDisturbanceGain:
        air("disturbance_d", "gain_rad", s.aircraft.disturbance_gain_rad);
        break;
      case Target::kDisturbanceWeight:
        aircraft["disturbance_d"]["weights"][static_cast<std::size_t>(p.col)] =
            format_number(s.aircraft.disturbance_weights[p.col]);
        aircraft_changed = true;
        break;
      // Limits are in degrees in the file: the value as drawn, which the loader turns into s's radians.
      case Target::kRateLimit:
      case Target::kPositionMin:
      case Target::kPositionMax: {
        const char* key = p.target == Target::kRateLimit     ? "rate_limit_deg_s"
                          : p.target == Target::kPositionMin ? "position_min_deg"
                                                             : "position_max_deg";
        aircraft["surfaces"][surface][key] = format_number(val.number);
        aircraft_changed = true;
        break;
      }
      case Target::kSlope:
        act("slope", s.actuator.slope);
        break;
      case Target::kDeadZoneWidth:
      case Target::kDeadZoneRight:
      case Target::kDeadZoneLeft:
        act("dead_zone_right_rad", s.actuator.deadzone_right_rad);
        act("dead_zone_left_rad", s.actuator.deadzone_left_rad);
        break;
      case Target::kBacklashGap:
      case Target::kBacklashRight:
      case Target::kBacklashLeft:
        act("backlash_right_rad", s.actuator.backlash_right_rad);
        act("backlash_left_rad", s.actuator.backlash_left_rad);
        break;
      case Target::kInitialState:
        scenario["initial_state"][kInitialStateKeys[p.row]] = format_number(val.number);
        break;
      case Target::kReferenceValue: {
        YAML::Node step = scenario["reference"][static_cast<std::size_t>(p.row)];
        step[step["value_deg_s"].IsDefined() ? "value_deg_s" : "value_deg"] = format_number(val.number);
        break;
      }
      case Target::kFault: {
        YAML::Node& f = faults[static_cast<std::size_t>(p.row)];
        if (val.kind == Value::Kind::kNone) break;
        f[fault_field_key(p.fault_field)] = format_value(val);
        if (p.fault_field == FaultField::kType) f["id"] = "campaign-fault-" + std::to_string(p.row);
        break;
      }
    }
  }
  YAML::Node fault_list = scenario["faults"];
  for (const YAML::Node& f : faults) fault_list.push_back(f);
  if (!faults.empty()) fault_list.SetStyle(YAML::EmitterStyle::Block);
  // The presets' own descriptions no longer describe the dispersed values.
  auto redescribe = [&what](YAML::Node& preset) {
    const std::string old = preset["description"].IsScalar() ? preset["description"].Scalar() + "; " : "";
    preset["description"] = old + "values dispersed for " + what;
  };
  redescribe(aircraft);
  redescribe(actuator);

  const std::string header = "# " + what + ". Written by fcs-campaign; re-fly: fcs-sim --scenario <this file>\n";
  const fs::path scenario_file = root / "scenarios" / (s.name + ".yaml");
  write_yaml(scenario_file, scenario, header);
  if (aircraft_changed) {
    write_yaml(root / "aircraft" / (aircraft_name + ".yaml"), aircraft, "# The aircraft of " + what + ".\n");
  } else {
    copy_verbatim(c.aircraft_file, root / "aircraft" / (aircraft_name + ".yaml"));
  }
  if (actuator_changed) {
    write_yaml(root / "actuators" / (actuator_name + ".yaml"), actuator, "# The actuators of " + what + ".\n");
  } else {
    copy_verbatim(c.actuator_file, root / "actuators" / (actuator_name + ".yaml"));
  }
  copy_verbatim(v.controller_file, root / "controllers" / (v.controller + ".yaml"));
  copy_verbatim(v.allocator_file, root / "allocators" / (v.allocator + ".yaml"));

  // deploy/launch.sh reads <scenario dir>/../services.yaml and the QoS file it names.
  if (!c.services_file.empty()) {
    copy_verbatim(c.services_file, root / "services.yaml");
    const YAML::Node services = YAML::LoadFile(c.services_file);
    const YAML::Node qos = services["qos_profiles_file"];
    if (qos.IsScalar()) {
      const fs::path rel(qos.Scalar());
      const fs::path from = fs::path(c.services_file).parent_path() / rel;
      if (rel.is_relative() && rel.lexically_normal().string().rfind("..", 0) != 0 && fs::exists(from)) {
        std::error_code ec;
        fs::create_directories((root / rel).parent_path(), ec);
        copy_verbatim(from, root / rel);
      }
    }
  }
  return scenario_file.string();
}

}  // namespace fcs::campaign
