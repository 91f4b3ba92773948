#include "fcs/config/loader.hpp"

#include "fcs/bus/bus_table.hpp"
#include "fcs/config/idl_fields.hpp"
#include "fcs/node/fields.hpp"
#include "validate.hpp"
#include "yaml_doc.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace fcs::config {

namespace {

namespace fs = std::filesystem;

using Doc = detail::YamlDoc;
using detail::Values;
using schema::FileKind;

Values validated(const Doc& d, FileKind kind) { return detail::validate(d, schema::file_schema(kind)); }

std::string indexed(const char* list, std::size_t i) { return std::string(list) + "[" + std::to_string(i) + "]"; }

// Finds <scenario dir>/../<kind>/<name>.yaml; an unknown name lists the ones that exist.
std::string preset_path(const Values& v, const std::string& key, const std::string& kind) {
  const std::string& name = v.text(key);
  if (name.find('/') != std::string::npos || name.find("..") != std::string::npos) {
    v.fail(key, "a preset name (no path separators)");
  }
  const fs::path dir = fs::absolute(fs::path(v.doc().path())).parent_path().parent_path() / kind;
  const fs::path file = dir / (name + ".yaml");
  std::error_code ec;  // e.g. a name too long for the file system: not found, not an exception
  if (fs::exists(file, ec)) return file.string();
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  v.doc().fail_msg(key, "unknown " + kind + " preset '" + name + "' (no file " + file.string() +
                            "; known: " + (names.empty() ? "none" : Doc::comma_list(names)) + ")");
}

SurfaceLimits surface_limits(const Values& v, const std::string& pre) {
  const double lo = v.number(pre + ".position_min_deg");
  const double hi = v.number(pre + ".position_max_deg");
  if (!(hi > lo)) {
    v.fail(pre + ".position_max_deg",
           "a number greater than position_min_deg (" + v.node(pre + ".position_min_deg").Scalar() + ")");
  }
  const double failsafe = v.number(pre + ".failsafe_position_deg");
  if (failsafe < lo || failsafe > hi) {
    v.fail(pre + ".failsafe_position_deg", "a number within [position_min_deg, position_max_deg]");
  }
  SurfaceLimits l;
  l.position_min_rad = lo * kRadPerDeg;
  l.position_max_rad = hi * kRadPerDeg;
  l.rate_limit_rad_s = v.number(pre + ".rate_limit_deg_s") * kRadPerDeg;
  l.failsafe_position_rad = failsafe * kRadPerDeg;
  return l;
}

}  // namespace

AircraftModel load_aircraft(const std::string& path) {
  const Doc d(path);
  const Values v = validated(d, FileKind::kAircraft);
  AircraftModel m;
  m.M = v.matrix<kStates, kStates>("M_si");
  m.Z_gamma = v.matrix<kStates, kSurfaces>("Z_gamma_si");
  for (int i = 0; i < kSurfaces; ++i) {
    const std::string name(kSurfaceNames[static_cast<std::size_t>(i)]);
    m.limits[static_cast<std::size_t>(i)] = surface_limits(v, "surfaces." + name);
  }
  m.uncertainty_enabled = v.flag("uncertainty_f_delta.enabled");
  m.f_delta_gain = v.number("uncertainty_f_delta.gain");
  m.f_delta_yaw_factor = v.number("uncertainty_f_delta.yaw_factor");
  m.disturbance_enabled = v.flag("disturbance_d.enabled");
  m.disturbance_gain_rad = v.number("disturbance_d.gain_rad");
  m.disturbance_weights = v.vector<kSurfaces>("disturbance_d.weights");
  return m;
}

ActuatorPreset load_actuator_preset(const std::string& path) {
  const Doc d(path);
  const Values v = validated(d, FileKind::kActuator);
  ActuatorPreset p;
  const std::string kind = v.text("nonlinearity");
  p.slope = v.number("slope");
  p.lag_time_constant_s = v.number("lag_time_constant_s");
  if (kind == "none") {
    p.kind = NonlinearityKind::kNone;
  } else if (kind == "dead_zone") {
    p.kind = NonlinearityKind::kDeadZone;
    p.deadzone_right_rad = v.number("dead_zone_right_rad");
    p.deadzone_left_rad = v.number("dead_zone_left_rad");
  } else {
    p.kind = NonlinearityKind::kBacklash;
    p.backlash_right_rad = v.number("backlash_right_rad");
    p.backlash_left_rad = v.number("backlash_left_rad");
    p.backlash_initial_output_rad = v.number("backlash_initial_output_rad");
  }
  return p;
}

AllocatorConfig load_allocator(const std::string& path) {
  const Doc d(path);
  const Values v = validated(d, FileKind::kAllocator);
  AllocatorConfig a;
  const std::string type = v.text("type");
  a.kind = type == "pseudo_inverse"                 ? AllocatorKind::kPseudoInverse
           : type == "redistributed_pseudo_inverse" ? AllocatorKind::kRedistributedPseudoInverse
                                                    : AllocatorKind::kWls;
  a.B_diagonal = v.vector<kSurfaces>("weights_B");
  if (a.kind != AllocatorKind::kWls) return a;
  a.wls.W_u_diagonal = v.vector<kSurfaces>("wls.W_u");
  a.wls.W_v_diagonal = v.vector<kAxes>("wls.W_v");
  a.wls.gamma = v.number("wls.gamma");
  a.wls.u_desired = v.vector<kSurfaces>("wls.u_desired_deg") * kRadPerDeg;
  a.wls.max_iterations = v.integer("wls.max_iterations");
  return a;
}

namespace {

// One fault's own keys (the rules that need the run or the aircraft are the caller's).
FaultSpec fault_spec(const Values& v, const std::string& pre) {
  FaultSpec s;
  const std::string type = v.text(pre + ".type");
  const auto t = fault_type_from_name(type);
  if (!t) throw std::logic_error("the schema's fault type '" + type + "' is unknown to fcs_core");
  s.type = *t;
  s.id = v.has(pre + ".id") ? v.text(pre + ".id") : v.doc().path() + ":" + pre;
  s.activation_s = v.number(pre + ".at_s");
  s.duration_s = v.number(pre + ".duration_s");
  switch (s.type) {
    case FaultType::kStuck:
      if (v.has(pre + ".angle_deg")) s.angle_rad = v.number(pre + ".angle_deg") * kRadPerDeg;
      break;
    case FaultType::kHardover: {
      const std::string dir = v.text(pre + ".direction");
      s.hardover = dir == "upper"   ? HardoverDirection::kUpper
                   : dir == "lower" ? HardoverDirection::kLower
                                    : HardoverDirection::kLatched;
      break;
    }
    case FaultType::kFloat:
      break;
    case FaultType::kLossOfEffectiveness:
    case FaultType::kRateDegradation:
      s.factor = v.number(pre + ".factor");
      break;
    case FaultType::kBias:
      s.bias_rad = v.number(pre + ".bias_deg") * kRadPerDeg;
      break;
    case FaultType::kDeadzoneGrowth:
    case FaultType::kBacklashGrowth:
      s.growth_rad = v.number(pre + ".growth_deg") * kRadPerDeg;
      break;
    case FaultType::kOscillation:
      s.amplitude_rad = v.number(pre + ".amplitude_deg") * kRadPerDeg;
      s.frequency_hz = v.number(pre + ".frequency_hz");
      s.oscillation = v.text(pre + ".mode") == "solid" ? OscillationMode::kSolid : OscillationMode::kLiquid;
      break;
  }
  return s;
}

std::vector<ScheduledFault> load_faults(const Values& v, const AircraftModel& aircraft, double duration_s) {
  std::vector<ScheduledFault> out;
  for (std::size_t i = 0; i < v.count("faults"); ++i) {
    const std::string pre = indexed("faults", i);
    ScheduledFault f;
    const std::string surface = v.text(pre + ".surface");
    f.surface = surface_index(surface);
    f.spec = fault_spec(v, pre);
    // A fault that would start after the run ends is a mistake in the file, not a no-op.
    if (!(f.spec.activation_s < duration_s)) v.fail(pre + ".at_s", "a time within the run [0, duration_s)");
    for (std::size_t j = 0; j < out.size() && v.has(pre + ".id"); ++j) {
      if (out[j].spec.id == f.spec.id) {
        v.doc().fail_msg(pre + ".id", "'" + f.spec.id + "' is already the id of " + indexed("faults", j));
      }
    }
    std::string why = validate_fault(f.spec, aircraft.limits[static_cast<std::size_t>(f.surface)]);
    if (!why.empty()) v.doc().fail_msg(pre, why.append(" (surface ").append(surface).append(")"));
    out.push_back(f);
  }
  return out;
}

ReferenceProfile load_reference(const Values& v) {
  std::vector<ReferenceStep> steps;
  for (std::size_t i = 0; i < v.count("reference"); ++i) {
    const std::string pre = indexed("reference", i);
    const std::string ch = v.text(pre + ".channel");
    ReferenceStep st;
    st.axis = ch == "alpha" ? 0 : ch == "beta" ? 1 : 2;
    st.value = v.number(pre + (st.axis == 2 ? ".value_deg_s" : ".value_deg")) * kRadPerDeg;
    st.start_s = v.number(pre + ".start_s");
    st.end_s = v.number(pre + ".end_s");
    if (!(st.end_s > st.start_s)) v.fail(pre + ".end_s", "a time after start_s");
    steps.push_back(st);
  }
  return ReferenceProfile(std::move(steps));
}

void load_timing(const Values& v, Scenario& s) {
  s.duration_s = v.number("duration_s");
  s.step_s = v.number("step_s");
  if (s.step_s > s.duration_s) v.fail("step_s", "a step no longer than duration_s");
  // Bounded, so that Scenario::steps() (llround) is defined; an infinite ratio would also pass the
  // whole-number test below as NaN.
  if (!(s.duration_s / s.step_s <= 1e9)) v.fail("duration_s", "at most 1e9 steps of step_s");
  if (std::abs(s.duration_s / s.step_s - std::round(s.duration_s / s.step_s)) > 1e-6) {
    v.fail("duration_s", "a whole number of steps of step_s");
  }
}

}  // namespace

ControllerConfig load_controller(const std::string& path) {
  const Doc d(path);
  const Values v = validated(d, FileKind::kController);
  ControllerConfig c;
  c.k1 = v.number("k1");
  c.J_diagonal = v.vector<kStates>("riccati_J_diagonal");
  c.max_riccati_relative_residual = v.number("riccati_max_relative_residual");
  if (v.text("type") == "baseline") {
    c.kind = ControllerKind::kBaseline;
    return c;
  }
  c.kind = ControllerKind::kAdaptiveNn;
  AdaptiveNnParameters& a = c.adaptive;
  a.k2 = v.number("k2");
  a.adaptation_gain = v.number("adaptation_gain_Gamma");
  a.rbf_nodes = v.integer("rbf.nodes");
  a.rbf_center_min = v.number("rbf.center_min");
  a.rbf_center_max = v.number("rbf.center_max");
  if (!(a.rbf_center_max > a.rbf_center_min)) v.fail("rbf.center_max", "a number greater than rbf.center_min");
  a.rbf_width_b = v.number("rbf.width_b");
  a.robust_term = v.text("robust_term") == "sign" ? RobustTerm::kSign : RobustTerm::kSaturation;
  a.boundary_layer_delta = v.number("boundary_layer_delta");
  return c;
}

namespace {

std::string joined(const std::vector<std::string>& items, const char* separator = ", ") {
  std::string out;
  for (const std::string& i : items) out += (out.empty() ? "" : separator) + i;
  return out;
}

// Names unique within a list: "'x' is already the name of watches[0]".
void unique_name(const Values& v, const char* list, std::size_t i, std::vector<std::string>& names) {
  const std::string key = indexed(list, i) + ".name";
  const std::string& name = v.text(key);
  const auto seen = std::find(names.begin(), names.end(), name);
  if (seen != names.end())
    v.doc().fail_msg(
        key, "'" + name + "' is already the name of " + indexed(list, static_cast<std::size_t>(seen - names.begin())));
  names.push_back(name);
}

std::vector<FdirAction> load_fdir_actions(const Values& v) {
  std::vector<FdirAction> out;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < v.count("actions"); ++i) {
    const std::string pre = indexed("actions", i);
    unique_name(v, "actions", i, names);
    FdirAction a;
    a.name = v.text(pre + ".name");
    const std::string& type = v.text(pre + ".type");
    a.type = type == "reconfigure"        ? FdirActionType::kReconfigure
             : type == "park"             ? FdirActionType::kPark
             : type == "switch_allocator" ? FdirActionType::kSwitchAllocator
                                          : FdirActionType::kEvent;
    a.severity = *fcs::severity_from_name(v.text(pre + ".severity"));  // the schema checked the name
    if (a.type == FdirActionType::kReconfigure || a.type == FdirActionType::kPark)
      a.surface = surface_index(v.text(pre + ".surface"));
    if (a.type == FdirActionType::kReconfigure) a.condition = *condition_from_name(v.text(pre + ".condition"));
    if (a.type == FdirActionType::kSwitchAllocator) {
      a.allocator = load_allocator(preset_path(v, pre + ".allocator", "allocators"));
      a.allocator->name = v.text(pre + ".allocator");
    }
    a.cooldown_ms = v.number(pre + ".cooldown_ms");
    out.push_back(a);
  }
  return out;
}

// The limit key a field's unit takes, and the factor to its SI value.
struct LimitKey {
  const char* unit;
  const char* key;
  double to_si;
};
constexpr LimitKey kLimitKeys[] = {{"", "limit", 1.0},
                                   {"rad", "limit_rad", 1.0},
                                   {"rad", "limit_deg", kRadPerDeg},
                                   {"rad/s", "limit_rad_s", 1.0},
                                   {"rad/s", "limit_deg_s", kRadPerDeg},
                                   {"rad/s^2", "limit_rad_s2", 1.0},
                                   {"s", "limit_s", 1.0}};

// Exactly one limit key, the one the field's unit (from the IDL) takes; the limit in SI.
double watch_limit(const Values& v, const std::string& pre, const std::string& what, const std::string& unit) {
  std::vector<std::string> takes, given;
  for (const LimitKey& k : kLimitKeys) {
    if (unit == k.unit) takes.push_back(k.key);
    if (v.has(pre + "." + k.key)) given.push_back(k.key);
  }
  const std::string in = unit.empty() ? "has no unit" : "is in " + unit;
  if (takes.empty()) v.doc().fail_msg(pre + ".field", what + " " + in + ": no limit key takes that unit");
  if (given.size() != 1) {
    v.doc().fail_msg(pre, (given.empty() ? "needs a limit: " : "has more than one limit (" + joined(given) + "): ") +
                              what + " " + in + ", give " + joined(takes, " or "));
  }
  const LimitKey* k =
      std::find_if(std::begin(kLimitKeys), std::end(kLimitKeys), [&](const LimitKey& x) { return given[0] == x.key; });
  const std::string key = pre + "." + k->key;
  if (unit != k->unit) v.doc().fail_msg(key, what + " " + in + ": give " + joined(takes, " or ") + " instead");
  return v.number(key) * k->to_si;
}

// "step, sim_time_s, x[0..4]": the fields, each array once.
std::string field_list(const std::vector<std::string>& paths) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < paths.size();) {
    const std::string& p = paths[i];
    const std::string base = p.substr(0, p.find('['));
    std::size_t n = 1;
    while (base != p && i + n < paths.size() && paths[i + n].rfind(base + "[", 0) == 0) ++n;
    out.push_back(n > 1 ? base + "[0.." + std::to_string(n - 1) + "]" : p);
    i += n;
  }
  return joined(out);
}

// The watch's topic and field against the bus table and the IDL (what fcs_dictionary.json lists).
void watch_field(const Values& v, const std::string& pre, FdirWatch& w) {
  w.topic = v.text(pre + ".topic");
  const auto& topics = node::watchable_topics();
  if (std::find(topics.begin(), topics.end(), w.topic) == topics.end()) {
    std::vector<std::string> names(topics.begin(), topics.end());
    v.fail(pre + ".topic", "a topic an fdir watch reads (" + joined(names) + ")");
  }
  w.field = v.text(pre + ".field");
  const std::vector<IdlField> fields = idl_fields(bus::topic_info(w.topic).type);
  const auto f = std::find_if(fields.begin(), fields.end(), [&](const IdlField& x) { return x.path == w.field; });
  w.field_index = node::watchable_field_index(w.topic, w.field);
  if (f == fields.end() || w.field_index < 0) {
    const std::string why = f == fields.end() ? "a field of " : "a watchable field of ";
    v.fail(pre + ".field", why + w.topic + " (" + field_list(node::watchable_fields(w.topic)) + ")");
  }
  w.unit = f->unit;
}

std::vector<FdirWatch> load_fdir_watches(const Values& v, const std::vector<FdirAction>& actions) {
  std::vector<FdirWatch> out;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < v.count("watches"); ++i) {
    const std::string pre = indexed("watches", i);
    unique_name(v, "watches", i, names);
    FdirWatch w;
    w.name = v.text(pre + ".name");
    watch_field(v, pre, w);
    w.comparison = *comparison_from_name(v.text(pre + ".comparison"));
    w.limit = watch_limit(v, pre, "field " + w.field + " of " + w.topic, w.unit);
    w.persistence_steps = v.integer(pre + ".persistence_steps");
    w.stale_age_ms = v.number(pre + ".stale_age_ms");
    const std::string& action = v.text(pre + ".action");
    std::vector<std::string> action_names;
    action_names.reserve(actions.size());
    for (const FdirAction& a : actions) action_names.push_back(a.name);
    const auto a = std::find(action_names.begin(), action_names.end(), action);
    if (a == action_names.end()) {
      v.fail(pre + ".action", action_names.empty()
                                  ? "the name of an action, but the file has no actions"
                                  : "the name of an action of this file (" + joined(action_names) + ")");
    }
    w.action = static_cast<int>(a - action_names.begin());
    out.push_back(w);
  }
  return out;
}

}  // namespace

FdirConfig load_fdir(const std::string& path) {
  const Doc d(path);
  const Values v = validated(d, FileKind::kFdir);
  FdirConfig f;
  const std::string mode = v.text("mode");
  f.mode = mode == "active" ? FdirMode::kActive : mode == "passive" ? FdirMode::kPassive : FdirMode::kDisabled;
  FdirDetection& p = f.detection;
  p.residual_threshold_rad = v.number("detection.residual_threshold_deg") * kRadPerDeg;
  p.persistence_steps = v.integer("detection.persistence_steps");
  p.recovery_steps = v.integer("detection.recovery_steps");
  p.still_threshold_rad = v.number("detection.still_threshold_deg") * kRadPerDeg;
  p.zero_tolerance_rad = v.number("detection.zero_tolerance_deg") * kRadPerDeg;
  p.stop_tolerance_rad = v.number("detection.stop_tolerance_deg") * kRadPerDeg;
  p.fit_tolerance = v.number("detection.fit_tolerance");
  if (!(p.fit_tolerance < 1.0)) v.fail("detection.fit_tolerance", "a number less than 1");
  p.full_rate_fraction = v.number("detection.full_rate_fraction");
  if (!(p.full_rate_fraction <= 1.0)) v.fail("detection.full_rate_fraction", "a number at most 1");
  if (v.has("response.allocator")) {
    f.response_allocator = load_allocator(preset_path(v, "response.allocator", "allocators"));
    f.response_allocator->name = v.text("response.allocator");
  }
  f.actions = load_fdir_actions(v);
  f.watches = load_fdir_watches(v, f.actions);
  return f;
}

Scenario load_scenario(const std::string& path) {
  const Doc d(path);
  const Values v = validated(d, FileKind::kScenario);
  Scenario s;
  s.source_file = path;
  s.name = v.text("name");
  s.aircraft = load_aircraft(preset_path(v, "aircraft", "aircraft"));
  s.actuator_preset_name = v.text("actuator");
  s.actuator = load_actuator_preset(preset_path(v, "actuator", "actuators"));
  s.allocator = load_allocator(preset_path(v, "allocator", "allocators"));
  s.allocator.name = v.text("allocator");
  const auto reconfiguration = reconfiguration_from_name(v.text("reconfiguration"));
  if (!reconfiguration) throw std::logic_error("the schema's reconfiguration choice is unknown to fcs_core");
  s.allocator.reconfiguration = *reconfiguration;
  s.controller = load_controller(preset_path(v, "controller", "controllers"));
  s.controller.name = v.text("controller");
  if (v.has("fdir")) {
    s.fdir = load_fdir(preset_path(v, "fdir", "fdir"));
    s.fdir.name = v.text("fdir");
    if (s.allocator.reconfiguration != Reconfiguration::kDetected) {
      if (s.fdir.response_allocator)
        v.fail("fdir", "an fdir preset without response.allocator, or reconfiguration: detected");
      for (const FdirAction& a : s.fdir.actions) {
        if (a.type == FdirActionType::kPark || a.type == FdirActionType::kSwitchAllocator)
          v.fail("fdir", "an fdir preset without park or switch_allocator actions (its action " + a.name +
                             "), or reconfiguration: detected");
      }
    }
  }
  if (s.allocator.reconfiguration == Reconfiguration::kDetected && s.fdir.mode != FdirMode::kActive) {
    v.fail("reconfiguration", "truth or none, or an fdir preset in active mode");
  }
  load_timing(v, s);
  const char* x0_keys[kStates] = {"alpha_deg", "beta_deg", "p_deg_s", "q_deg_s", "r_deg_s"};
  for (int i = 0; i < kStates; ++i) {
    s.initial_state[i] = v.number(std::string("initial_state.") + x0_keys[i]) * kRadPerDeg;
  }
  s.reference = load_reference(v);
  s.faults = load_faults(v, s.aircraft, s.duration_s);
  return s;
}

}  // namespace fcs::config
