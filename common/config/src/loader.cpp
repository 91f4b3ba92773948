#include "fcs/config/loader.hpp"

#include "yaml_doc.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>

namespace fcs::config {

namespace {

namespace fs = std::filesystem;

using Doc = detail::YamlDoc;

// Finds <scenario dir>/../<kind>/<name>.yaml; an unknown name lists the ones that exist.
std::string preset_path(const Doc& scenario, const std::string& key, const std::string& kind) {
  const std::string name = scenario.string(scenario.root(), "", key);
  if (name.find('/') != std::string::npos || name.find("..") != std::string::npos) {
    scenario.fail(key, "a preset name (no path separators)", scenario.root()[key]);
  }
  const fs::path dir = fs::absolute(fs::path(scenario.path())).parent_path().parent_path() / kind;
  const fs::path file = dir / (name + ".yaml");
  std::error_code ec;  // e.g. a name too long for the file system: not found, not an exception
  if (fs::exists(file, ec)) return file.string();
  std::string known;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
  scenario.fail_msg(key, "unknown " + kind + " preset '" + name + "' (no file " + file.string() + "; known: " +
                             (known.empty() ? "none" : known) + ")");
}

}  // namespace

AircraftModel load_aircraft(const std::string& path) {
  const Doc d(path);
  const YAML::Node& r = d.root();
  d.only_keys(r, "", {"name", "description", "M_si", "Z_gamma_si", "surfaces", "uncertainty_f_delta", "disturbance_d"});
  AircraftModel m;
  m.M = d.matrix<kStates, kStates>(r, "", "M_si");
  m.Z_gamma = d.matrix<kStates, kSurfaces>(r, "", "Z_gamma_si");

  const YAML::Node surfaces = d.mapping(r, "", "surfaces");
  for (const auto& kv : surfaces) {
    const std::string n = d.key_name(kv.first, "surfaces");
    if (surface_index(n) < 0) {
      d.fail_msg("surfaces." + n, "unknown surface (known: left_elevon, right_elevon, pitch_flap, left_amt, right_amt)");
    }
  }
  for (int i = 0; i < kSurfaces; ++i) {
    const std::string name(kSurfaceNames[static_cast<std::size_t>(i)]);
    const std::string pre = "surfaces." + name;
    const YAML::Node s = d.mapping(surfaces, "surfaces", name);
    d.only_keys(s, pre, {"position_min_deg", "position_max_deg", "rate_limit_deg_s", "failsafe_position_deg"});
    SurfaceLimits& l = m.limits[static_cast<std::size_t>(i)];
    const double lo = d.number(s, pre, "position_min_deg");
    const double hi = d.number(s, pre, "position_max_deg");
    if (!(hi > lo)) d.fail(pre + ".position_max_deg", "a number greater than position_min_deg (" + s["position_min_deg"].Scalar() + ")", s["position_max_deg"]);
    const double rate = d.positive(s, pre, "rate_limit_deg_s");
    const double fs_pos = d.number(s, pre, "failsafe_position_deg");
    if (fs_pos < lo || fs_pos > hi) d.fail(pre + ".failsafe_position_deg", "a number within [position_min_deg, position_max_deg]", s["failsafe_position_deg"]);
    l.position_min_rad = lo * kRadPerDeg;
    l.position_max_rad = hi * kRadPerDeg;
    l.rate_limit_rad_s = rate * kRadPerDeg;
    l.failsafe_position_rad = fs_pos * kRadPerDeg;
  }

  const YAML::Node u = d.mapping(r, "", "uncertainty_f_delta");
  d.only_keys(u, "uncertainty_f_delta", {"enabled", "gain", "yaw_factor"});
  m.uncertainty_enabled = d.boolean(u, "uncertainty_f_delta", "enabled");
  m.f_delta_gain = d.number(u, "uncertainty_f_delta", "gain");
  m.f_delta_yaw_factor = d.number(u, "uncertainty_f_delta", "yaw_factor");

  const YAML::Node dd = d.mapping(r, "", "disturbance_d");
  d.only_keys(dd, "disturbance_d", {"enabled", "gain_rad", "weights"});
  m.disturbance_enabled = d.boolean(dd, "disturbance_d", "enabled");
  m.disturbance_gain_rad = d.number(dd, "disturbance_d", "gain_rad");
  m.disturbance_weights = d.vector<kSurfaces>(dd, "disturbance_d", "weights");
  return m;
}

ActuatorPreset load_actuator_preset(const std::string& path) {
  const Doc d(path);
  const YAML::Node& r = d.root();
  ActuatorPreset p;
  const std::string kind = d.one_of(r, "", "nonlinearity", {"none", "dead_zone", "backlash"});
  p.slope = d.positive(r, "", "slope");
  p.lag_time_constant_s = d.non_negative(r, "", "lag_time_constant_s");
  if (kind == "none") {
    d.only_keys(r, "", {"description", "nonlinearity", "slope", "lag_time_constant_s"});
    p.kind = NonlinearityKind::kNone;
  } else if (kind == "dead_zone") {
    d.only_keys(r, "", {"description", "nonlinearity", "slope", "lag_time_constant_s", "dead_zone_right_rad", "dead_zone_left_rad"});
    p.kind = NonlinearityKind::kDeadZone;
    p.deadzone_right_rad = d.positive(r, "", "dead_zone_right_rad");
    p.deadzone_left_rad = d.positive(r, "", "dead_zone_left_rad");
  } else {
    d.only_keys(r, "", {"description", "nonlinearity", "slope", "lag_time_constant_s", "backlash_right_rad", "backlash_left_rad", "backlash_initial_output_rad"});
    p.kind = NonlinearityKind::kBacklash;
    p.backlash_right_rad = d.positive(r, "", "backlash_right_rad");
    p.backlash_left_rad = d.number(r, "", "backlash_left_rad");
    if (!(p.backlash_left_rad < 0.0)) d.fail("backlash_left_rad", "a number < 0 (Z_l < 0, eq. 10)", r["backlash_left_rad"]);
    p.backlash_initial_output_rad = d.number(r, "", "backlash_initial_output_rad");
  }
  return p;
}

AllocatorConfig load_allocator(const std::string& path) {
  const Doc d(path);
  const YAML::Node& r = d.root();
  AllocatorConfig a;
  const std::string type = d.one_of(r, "", "type", {"pseudo_inverse", "redistributed_pseudo_inverse", "wls"});
  a.kind = type == "pseudo_inverse"                 ? AllocatorKind::kPseudoInverse
           : type == "redistributed_pseudo_inverse" ? AllocatorKind::kRedistributedPseudoInverse
                                                    : AllocatorKind::kWls;
  a.B_diagonal = d.vector<kSurfaces>(r, "", "weights_B");
  for (int i = 0; i < kSurfaces; ++i) {
    if (!(a.B_diagonal[i] > 0.0)) d.fail("weights_B[" + std::to_string(i) + "]", "a number > 0", r["weights_B"][i]);
  }
  if (a.kind != AllocatorKind::kWls) {
    d.only_keys(r, "", {"description", "type", "weights_B"});
    return a;
  }
  d.only_keys(r, "", {"description", "type", "weights_B", "wls"});
  const YAML::Node w = d.mapping(r, "", "wls");
  d.only_keys(w, "wls", {"W_u", "W_v", "gamma", "u_desired_deg", "max_iterations"});
  a.wls.W_u_diagonal = d.vector<kSurfaces>(w, "wls", "W_u");
  a.wls.W_v_diagonal = d.vector<kAxes>(w, "wls", "W_v");
  for (int i = 0; i < kSurfaces; ++i)
    if (!(a.wls.W_u_diagonal[i] > 0.0)) d.fail("wls.W_u[" + std::to_string(i) + "]", "a number > 0", w["W_u"][i]);
  for (int i = 0; i < kAxes; ++i)
    if (!(a.wls.W_v_diagonal[i] > 0.0)) d.fail("wls.W_v[" + std::to_string(i) + "]", "a number > 0", w["W_v"][i]);
  a.wls.gamma = d.positive(w, "wls", "gamma");
  a.wls.u_desired = d.vector<kSurfaces>(w, "wls", "u_desired_deg") * kRadPerDeg;
  a.wls.max_iterations = d.integer(w, "wls", "max_iterations", 1);
  return a;
}

namespace {
std::vector<ScheduledFault> load_faults(const Doc& d, const AircraftModel& aircraft, double duration_s) {
  std::vector<ScheduledFault> out;
  const YAML::Node list = d.child(d.root(), "", "faults");
  if (!list.IsSequence()) d.fail("faults", "a list of faults {surface, type, at_s, ...} (or [])", list);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string pre = "faults[" + std::to_string(i) + "]";
    const YAML::Node e = list[i];
    if (!e.IsMap()) d.fail(pre, "a mapping {surface, type, at_s, ...}", e);
    ScheduledFault f;
    const std::string surface = d.string(e, pre, "surface");
    f.surface = surface_index(surface);
    if (f.surface < 0) {
      d.fail(pre + ".surface", "one of left_elevon, right_elevon, pitch_flap, left_amt, right_amt", e["surface"]);
    }
    const std::string type = d.one_of(e, pre, "type",
                                      {"stuck", "hardover", "float", "loss_of_effectiveness", "bias", "rate_degradation",
                                       "deadzone_growth", "backlash_growth", "oscillation"});
    FaultSpec& s = f.spec;
    s.type = *fault_type_from_name(type);
    s.id = e["id"].IsDefined() ? d.string(e, pre, "id") : d.path() + ":" + pre;
    s.activation_s = d.non_negative(e, pre, "at_s");
    // A fault that would start after the run ends is a mistake in the file, not a no-op.
    if (!(s.activation_s < duration_s)) d.fail(pre + ".at_s", "a time within the run [0, duration_s)", e["at_s"]);
    if (e["id"].IsDefined()) {
      for (std::size_t j = 0; j < out.size(); ++j) {
        if (out[j].spec.id == s.id) {
          d.fail_msg(pre + ".id", "'" + s.id + "' is already the id of faults[" + std::to_string(j) + "]");
        }
      }
    }
    s.duration_s = e["duration_s"].IsDefined() ? d.non_negative(e, pre, "duration_s") : 0.0;
    switch (s.type) {
      case FaultType::kStuck:
        d.only_keys(e, pre, {"surface", "type", "id", "at_s", "duration_s", "angle_deg"});
        if (e["angle_deg"].IsDefined()) s.angle_rad = d.number(e, pre, "angle_deg") * kRadPerDeg;
        break;
      case FaultType::kHardover: {
        d.only_keys(e, pre, {"surface", "type", "id", "at_s", "duration_s", "direction"});
        const std::string dir = e["direction"].IsDefined() ? d.one_of(e, pre, "direction", {"latched", "upper", "lower"}) : "latched";
        s.hardover = dir == "upper" ? HardoverDirection::kUpper : dir == "lower" ? HardoverDirection::kLower : HardoverDirection::kLatched;
        break;
      }
      case FaultType::kFloat:
        d.only_keys(e, pre, {"surface", "type", "id", "at_s", "duration_s"});
        break;
      case FaultType::kLossOfEffectiveness:
      case FaultType::kRateDegradation:
        d.only_keys(e, pre, {"surface", "type", "id", "at_s", "duration_s", "factor"});
        s.factor = d.number(e, pre, "factor");
        break;
      case FaultType::kBias:
        d.only_keys(e, pre, {"surface", "type", "id", "at_s", "duration_s", "bias_deg"});
        s.bias_rad = d.number(e, pre, "bias_deg") * kRadPerDeg;
        break;
      case FaultType::kDeadzoneGrowth:
      case FaultType::kBacklashGrowth:
        d.only_keys(e, pre, {"surface", "type", "id", "at_s", "duration_s", "growth_deg"});
        s.growth_rad = d.number(e, pre, "growth_deg") * kRadPerDeg;
        break;
      case FaultType::kOscillation: {
        d.only_keys(e, pre, {"surface", "type", "id", "at_s", "duration_s", "amplitude_deg", "frequency_hz", "mode"});
        s.amplitude_rad = d.number(e, pre, "amplitude_deg") * kRadPerDeg;
        s.frequency_hz = d.positive(e, pre, "frequency_hz");
        const std::string mode = d.one_of(e, pre, "mode", {"liquid", "solid"});
        s.oscillation = mode == "solid" ? OscillationMode::kSolid : OscillationMode::kLiquid;
        break;
      }
    }
    const std::string why = validate_fault(s, aircraft.limits[static_cast<std::size_t>(f.surface)]);
    if (!why.empty()) d.fail_msg(pre, why + " (surface " + surface + ")");
    out.push_back(f);
  }
  return out;
}
}  // namespace

ControllerConfig load_controller(const std::string& path) {
  const Doc d(path);
  const YAML::Node& r = d.root();
  ControllerConfig c;
  const std::string type = d.one_of(r, "", "type", {"adaptive_nn", "baseline"});
  c.k1 = d.positive(r, "", "k1");
  c.J_diagonal = d.vector<kStates>(r, "", "riccati_J_diagonal");
  for (int i = 0; i < kStates; ++i) {
    if (!(c.J_diagonal[i] > 0.0)) d.fail("riccati_J_diagonal[" + std::to_string(i) + "]", "a number > 0 (J positive definite)", r["riccati_J_diagonal"][i]);
  }
  c.max_riccati_relative_residual = d.positive(r, "", "riccati_max_relative_residual");
  if (type == "baseline") {
    d.only_keys(r, "", {"description", "type", "k1", "riccati_J_diagonal", "riccati_max_relative_residual"});
    c.kind = ControllerKind::kBaseline;
    return c;
  }
  d.only_keys(r, "", {"description", "type", "k1", "riccati_J_diagonal", "riccati_max_relative_residual", "k2",
                      "adaptation_gain_Gamma", "rbf", "robust_term", "boundary_layer_delta"});
  c.kind = ControllerKind::kAdaptiveNn;
  AdaptiveNnParameters& a = c.adaptive;
  a.k2 = d.non_negative(r, "", "k2");
  a.adaptation_gain = d.non_negative(r, "", "adaptation_gain_Gamma");
  const YAML::Node rbf = d.mapping(r, "", "rbf");
  d.only_keys(rbf, "rbf", {"nodes", "center_min", "center_max", "width_b"});
  a.rbf_nodes = d.integer(rbf, "rbf", "nodes", 2);
  a.rbf_center_min = d.number(rbf, "rbf", "center_min");
  a.rbf_center_max = d.number(rbf, "rbf", "center_max");
  if (!(a.rbf_center_max > a.rbf_center_min)) d.fail("rbf.center_max", "a number greater than rbf.center_min", rbf["center_max"]);
  a.rbf_width_b = d.positive(rbf, "rbf", "width_b");
  const std::string robust = d.one_of(r, "", "robust_term", {"sign", "saturation"});
  a.robust_term = robust == "sign" ? RobustTerm::kSign : RobustTerm::kSaturation;
  a.boundary_layer_delta = d.positive(r, "", "boundary_layer_delta");
  return c;
}

Scenario load_scenario(const std::string& path) {
  const Doc d(path);
  const YAML::Node& r = d.root();
  d.only_keys(r, "", {"name", "description", "aircraft", "actuator", "allocator", "reconfiguration", "controller",
                      "duration_s", "step_s", "initial_state", "reference", "faults"});
  Scenario s;
  s.source_file = path;
  s.name = d.string(r, "", "name");
  s.aircraft = load_aircraft(preset_path(d, "aircraft", "aircraft"));
  s.actuator_preset_name = d.string(r, "", "actuator");
  s.actuator = load_actuator_preset(preset_path(d, "actuator", "actuators"));
  s.allocator = load_allocator(preset_path(d, "allocator", "allocators"));
  s.allocator.name = d.string(r, "", "allocator");
  s.allocator.reconfiguration = d.boolean(r, "", "reconfiguration");
  s.controller = load_controller(preset_path(d, "controller", "controllers"));
  s.controller.name = d.string(r, "", "controller");

  s.duration_s = d.positive(r, "", "duration_s");
  s.step_s = d.positive(r, "", "step_s");
  if (s.step_s > s.duration_s) d.fail("step_s", "a step no longer than duration_s", r["step_s"]);
  // Bounded, so that Scenario::steps() (llround) is defined; an infinite ratio would also pass the
  // whole-number test below as NaN.
  if (!(s.duration_s / s.step_s <= 1e9)) d.fail("duration_s", "at most 1e9 steps of step_s", r["duration_s"]);
  if (std::abs(s.duration_s / s.step_s - std::round(s.duration_s / s.step_s)) > 1e-6) {
    d.fail("duration_s", "a whole number of steps of step_s", r["duration_s"]);
  }

  const YAML::Node x0 = d.mapping(r, "", "initial_state");
  d.only_keys(x0, "initial_state", {"alpha_deg", "beta_deg", "p_deg_s", "q_deg_s", "r_deg_s"});
  const char* x0_keys[kStates] = {"alpha_deg", "beta_deg", "p_deg_s", "q_deg_s", "r_deg_s"};
  for (int i = 0; i < kStates; ++i) s.initial_state[i] = d.number(x0, "initial_state", x0_keys[i]) * kRadPerDeg;

  const YAML::Node ref = d.child(r, "", "reference");
  if (!ref.IsSequence()) d.fail("reference", "a list of steps {channel, value_deg | value_deg_s, start_s, end_s}", ref);
  std::vector<ReferenceStep> steps;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const std::string pre = "reference[" + std::to_string(i) + "]";
    const YAML::Node e = ref[i];
    if (!e.IsMap()) d.fail(pre, "a mapping {channel, value_deg | value_deg_s, start_s, end_s}", e);
    ReferenceStep st;
    const std::string ch = d.one_of(e, pre, "channel", {"alpha", "beta", "p"});
    st.axis = ch == "alpha" ? 0 : ch == "beta" ? 1 : 2;
    const char* value_key = st.axis == 2 ? "value_deg_s" : "value_deg";
    d.only_keys(e, pre, {"channel", value_key, "start_s", "end_s"});
    st.value = d.number(e, pre, value_key) * kRadPerDeg;
    st.start_s = d.non_negative(e, pre, "start_s");
    st.end_s = d.number(e, pre, "end_s");
    if (!(st.end_s > st.start_s)) d.fail(pre + ".end_s", "a time after start_s", e["end_s"]);
    steps.push_back(st);
  }
  s.reference = ReferenceProfile(std::move(steps));
  s.faults = load_faults(d, s.aircraft, s.duration_s);
  return s;
}

}  // namespace fcs::config
