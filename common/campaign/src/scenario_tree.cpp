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

void create_tree_dirs(const fs::path& root) {
  for (const char* kind : {"scenarios", "aircraft", "actuators", "controllers", "allocators"}) {
    std::error_code ec;
    fs::create_directories(root / kind, ec);
    if (ec) throw std::runtime_error("cannot create " + (root / kind).string() + ": " + ec.message());
  }
}

// The base files a run rewrites, as loaded, and whether the run changed each preset's values.
struct TreeDocs {
  YAML::Node scenario, aircraft, actuator;
  bool aircraft_changed = false, actuator_changed = false;

  void z_entry(const Scenario& s, int row, int col) {
    aircraft["Z_gamma_si"][static_cast<std::size_t>(row)][static_cast<std::size_t>(col)] =
        format_number(s.aircraft.Z_gamma(row, col));
    aircraft_changed = true;
  }
  void air(const char* section, const char* key, double value) {
    aircraft[section][key] = format_number(value);
    aircraft_changed = true;
  }
  void act(const char* key, double value) {
    actuator[key] = format_number(value);
    actuator_changed = true;
  }
};

// The name, description, presets and duration of the run in its scenario file.
void write_scenario_header(const Campaign& c, const Variant& v, const Scenario& s, const std::string& what,
                           YAML::Node& scenario) {
  scenario["name"] = s.name;
  scenario["description"] = what + ", written by fcs-campaign";
  scenario["controller"] = v.controller;
  scenario["allocator"] = v.allocator;
  scenario["reconfiguration"] = reconfiguration_name(v.reconfiguration);
  if (c.duration_s) scenario["duration_s"] = format_number(*c.duration_s);
}

// Writes one drawn value where the loader reads it: the value as flown (`s`), or, for keys in degrees,
// the value as drawn. A fault field goes into its entry of `faults`.
void write_value(const Parameter& p, const Value& val, const Scenario& s, TreeDocs& d,
                 std::vector<YAML::Node>& faults) {
  switch (p.target) {
    case Target::kZGammaEntry:
    case Target::kZGammaEntryScale:
      d.z_entry(s, p.row, p.col);
      break;
    case Target::kZGammaRowScale:
      for (int j = 0; j < kSurfaces; ++j) d.z_entry(s, p.row, j);
      break;
    case Target::kFDeltaGain:
      d.air("uncertainty_f_delta", "gain", s.aircraft.f_delta_gain);
      break;
    case Target::kFDeltaYawFactor:
      d.air("uncertainty_f_delta", "yaw_factor", s.aircraft.f_delta_yaw_factor);
      break;
    case Target::kDisturbanceGain:
      d.air("disturbance_d", "gain_rad", s.aircraft.disturbance_gain_rad);
      break;
    case Target::kDisturbanceWeight:
      d.aircraft["disturbance_d"]["weights"][static_cast<std::size_t>(p.col)] =
          format_number(s.aircraft.disturbance_weights[p.col]);
      d.aircraft_changed = true;
      break;
    // Limits are in degrees in the file: the value as drawn, which the loader turns into s's radians.
    case Target::kRateLimit:
    case Target::kPositionMin:
    case Target::kPositionMax: {
      const std::string surface(kSurfaceNames[static_cast<std::size_t>(p.col)]);
      const char* key = p.target == Target::kRateLimit     ? "rate_limit_deg_s"
                        : p.target == Target::kPositionMin ? "position_min_deg"
                                                           : "position_max_deg";
      d.aircraft["surfaces"][surface][key] = format_number(val.number);
      d.aircraft_changed = true;
      break;
    }
    case Target::kSlope:
      d.act("slope", s.actuator.slope);
      break;
    case Target::kDeadZoneWidth:
    case Target::kDeadZoneRight:
    case Target::kDeadZoneLeft:
      d.act("dead_zone_right_rad", s.actuator.deadzone_right_rad);
      d.act("dead_zone_left_rad", s.actuator.deadzone_left_rad);
      break;
    case Target::kBacklashGap:
    case Target::kBacklashRight:
    case Target::kBacklashLeft:
      d.act("backlash_right_rad", s.actuator.backlash_right_rad);
      d.act("backlash_left_rad", s.actuator.backlash_left_rad);
      break;
    case Target::kInitialState:
      d.scenario["initial_state"][kInitialStateKeys[p.row]] = format_number(val.number);
      break;
    case Target::kReferenceValue: {
      YAML::Node step = d.scenario["reference"][static_cast<std::size_t>(p.row)];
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

// The drawn faults after the base scenario's.
void append_faults(YAML::Node& scenario, const std::vector<YAML::Node>& faults) {
  YAML::Node fault_list = scenario["faults"];
  for (const YAML::Node& f : faults) fault_list.push_back(f);
  if (!faults.empty()) fault_list.SetStyle(YAML::EmitterStyle::Block);
}

// The preset's own description no longer describes the dispersed values.
void redescribe(YAML::Node& preset, const std::string& what) {
  const std::string old = preset["description"].IsScalar() ? preset["description"].Scalar() + "; " : "";
  preset["description"] = old + "values dispersed for " + what;
}

// A preset the run changed is written out; one it did not is copied byte for byte.
void write_preset(bool changed, const YAML::Node& preset, const std::string& header, const std::string& source,
                  const fs::path& to) {
  if (changed) {
    write_yaml(to, preset, header);
  } else {
    copy_verbatim(source, to);
  }
}

// deploy/launch.sh reads <scenario dir>/../services.yaml and the QoS file it names (when that is
// inside the services file's directory).
void copy_services(const std::string& services_file, const fs::path& root) {
  copy_verbatim(services_file, root / "services.yaml");
  const YAML::Node services = YAML::LoadFile(services_file);
  const YAML::Node qos = services["qos_profiles_file"];
  if (!qos.IsScalar()) return;
  const fs::path rel(qos.Scalar());
  const fs::path from = fs::path(services_file).parent_path() / rel;
  if (rel.is_relative() && rel.lexically_normal().string().rfind("..", 0) != 0 && fs::exists(from)) {
    std::error_code ec;
    fs::create_directories((root / rel).parent_path(), ec);
    copy_verbatim(from, root / rel);
  }
}

}  // namespace

std::string write_scenario_tree(const Campaign& c, const Sample& sample, std::size_t variant, const std::string& dir) {
  const Scenario s = scenario_for(c, sample, variant);  // the values as flown
  const Variant& v = c.variants.at(variant);
  const fs::path root(dir);
  create_tree_dirs(root);

  TreeDocs d;
  d.scenario = YAML::LoadFile(c.base_scenario_file);
  d.aircraft = YAML::LoadFile(c.aircraft_file);
  d.actuator = YAML::LoadFile(c.actuator_file);
  const std::string aircraft_name = d.scenario["aircraft"].Scalar();
  const std::string actuator_name = d.scenario["actuator"].Scalar();

  const std::string what = "run " + std::to_string(sample.run) + " of campaign " + c.name + " (seed " +
                           std::to_string(sample.seed) + "), variant " + v.name;
  write_scenario_header(c, v, s, what, d.scenario);
  std::vector<YAML::Node> faults(static_cast<std::size_t>(c.fault_count));
  for (std::size_t i = 0; i < c.parameters.size(); ++i) write_value(c.parameters[i], sample.values[i], s, d, faults);
  append_faults(d.scenario, faults);
  redescribe(d.aircraft, what);
  redescribe(d.actuator, what);

  const std::string header = "# " + what + ". Written by fcs-campaign; re-fly: fcs-sim --scenario <this file>\n";
  const fs::path scenario_file = root / "scenarios" / (s.name + ".yaml");
  write_yaml(scenario_file, d.scenario, header);
  write_preset(d.aircraft_changed, d.aircraft, "# The aircraft of " + what + ".\n", c.aircraft_file,
               root / "aircraft" / (aircraft_name + ".yaml"));
  write_preset(d.actuator_changed, d.actuator, "# The actuators of " + what + ".\n", c.actuator_file,
               root / "actuators" / (actuator_name + ".yaml"));
  copy_verbatim(v.controller_file, root / "controllers" / (v.controller + ".yaml"));
  copy_verbatim(v.allocator_file, root / "allocators" / (v.allocator + ".yaml"));
  if (!c.services_file.empty()) copy_services(c.services_file, root);
  return scenario_file.string();
}

}  // namespace fcs::campaign
