// The scenario and preset loaders: each file validated against its table, read into its struct
// through the keys' bindings (presets loaded where the scenario names them), then the rules
// across keys, which the tables list.
#include "fcs/config/loader.hpp"

#include "binding.hpp"
#include "fcs/bus/bus_table.hpp"
#include "fcs/config/idl_fields.hpp"
#include "fcs/config/parameters.hpp"
#include "fcs/node/fields.hpp"
#include "parameter_yaml.hpp"
#include "table.hpp"
#include "validate.hpp"
#include "yaml_doc.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace fcs::config {

namespace detail {

std::string preset_path(const Values& all, const Value& v) {
  namespace fs = std::filesystem;
  const std::string& name = v.text;
  const std::string& kind = v.key->noun;
  if (name.find('/') != std::string::npos || name.find("..") != std::string::npos) {
    all.doc().fail(v.path, "a preset name (no path separators)", v.node);
  }
  const fs::path dir = fs::absolute(fs::path(all.doc().path())).parent_path().parent_path() / kind;
  const fs::path file = dir / (name + ".yaml");
  std::error_code ec;  // e.g. a name too long for the file system: not found, not an exception
  if (fs::exists(file, ec)) return file.string();
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  all.doc().fail_msg(v.path, "unknown " + kind + " preset '" + name + "' (no file " + file.string() +
                                 "; known: " + (names.empty() ? "none" : YamlDoc::comma_list(names)) + ")");
}

}  // namespace detail

namespace {

using Doc = detail::YamlDoc;
using detail::Values;
using schema::FileKind;

Values validated(const Doc& d, FileKind kind) { return detail::validate(d, schema::file_schema(kind)); }

std::string indexed(const char* list, std::size_t i) { return std::string(list) + "[" + std::to_string(i) + "]"; }

std::string joined(const std::vector<std::string>& items, const char* separator = ", ") {
  std::string out;
  for (const std::string& i : items) out += (out.empty() ? "" : separator) + i;
  return out;
}

// Each surface's limits in order, compared as written (degrees).
void check_surface_limits(const Values& v) {
  for (std::string_view surface : kSurfaceNames) {
    const std::string pre = "surfaces." + std::string(surface);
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
  }
}

}  // namespace

AircraftModel load_aircraft(const std::string& path) {
  const Doc d(path);
  const Values v = validated(d, FileKind::kAircraft);
  AircraftModel m = detail::read_as<AircraftModel>(v);
  check_surface_limits(v);
  return m;
}

ActuatorPreset load_actuator_preset(const std::string& path) {
  const Doc d(path);
  return detail::read_as<ActuatorPreset>(validated(d, FileKind::kActuator));
}

AllocatorConfig load_allocator(const std::string& path) {
  const Doc d(path);
  return detail::read_as<AllocatorConfig>(validated(d, FileKind::kAllocator));
}

ControllerConfig load_controller(const std::string& path) {
  const Doc d(path);
  const Values v = validated(d, FileKind::kController);
  ControllerConfig c = detail::read_as<ControllerConfig>(v);
  if (c.kind == ControllerKind::kAdaptiveNn && !(c.adaptive.rbf_center_max > c.adaptive.rbf_center_min)) {
    v.fail("rbf.center_max", "a number greater than rbf.center_min");
  }
  return c;
}

namespace {

// ---------------------------------------------------------------- fdir rules

// Names unique within a list: "'x' is already the name of watches[0]".
void unique_names(const Values& v, const char* list) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < v.count(list); ++i) {
    const std::string key = indexed(list, i) + ".name";
    const std::string& name = v.text(key);
    const auto seen = std::find(names.begin(), names.end(), name);
    if (seen != names.end()) {
      v.doc().fail_msg(key, "'" + name + "' is already the name of " +
                                indexed(list, static_cast<std::size_t>(seen - names.begin())));
    }
    names.push_back(name);
  }
}

// The limit keys of a watch, from the table: each takes the fields in the SI unit its own unit
// converts to (limit_deg: rad).
struct LimitKey {
  std::string key;
  std::string si_unit;
};
std::vector<LimitKey> limit_keys() {
  std::vector<LimitKey> out;
  for (const schema::Key* k : detail::children(schema::file_schema(FileKind::kFdir), "watches[]")) {
    const std::string name = schema::leaf_name(k->path);
    if (name.rfind("limit", 0) != 0) continue;
    std::string unit = k->unit;
    if (detail::in_degrees(*k)) unit.replace(0, 3, "rad");
    out.push_back({name, unit});
  }
  return out;
}

// Exactly one limit key, the one the field's unit (from the IDL) takes.
void check_watch_limit(const Values& v, const std::string& pre, const std::string& what, const std::string& unit) {
  std::vector<std::string> takes, given;
  for (const LimitKey& k : limit_keys()) {
    if (unit == k.si_unit) takes.push_back(k.key);
    if (v.has(pre + "." + k.key)) given.push_back(k.key);
  }
  const std::string in = unit.empty() ? "has no unit" : "is in " + unit;
  if (takes.empty()) v.doc().fail_msg(pre + ".field", what + " " + in + ": no limit key takes that unit");
  if (given.size() != 1) {
    v.doc().fail_msg(pre, (given.empty() ? "needs a limit: " : "has more than one limit (" + joined(given) + "): ") +
                              what + " " + in + ", give " + joined(takes, " or "));
  }
  if (std::find(takes.begin(), takes.end(), given[0]) == takes.end()) {
    v.doc().fail_msg(pre + "." + given[0], what + " " + in + ": give " + joined(takes, " or ") + " instead");
  }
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
  const auto& topics = node::watchable_topics();
  if (std::find(topics.begin(), topics.end(), w.topic) == topics.end()) {
    std::vector<std::string> names(topics.begin(), topics.end());
    v.fail(pre + ".topic", "a topic an fdir watch reads (" + joined(names) + ")");
  }
  const std::vector<IdlField> fields = idl_fields(bus::topic_info(w.topic).type);
  const auto f = std::find_if(fields.begin(), fields.end(), [&](const IdlField& x) { return x.path == w.field; });
  w.field_index = node::watchable_field_index(w.topic, w.field);
  if (f == fields.end() || w.field_index < 0) {
    const std::string why = f == fields.end() ? "a field of " : "a watchable field of ";
    v.fail(pre + ".field", why + w.topic + " (" + field_list(node::watchable_fields(w.topic)) + ")");
  }
  w.unit = f->unit;
}

void check_watches(const Values& v, FdirConfig& f) {
  unique_names(v, "watches");
  std::vector<std::string> action_names;
  action_names.reserve(f.actions.size());
  for (const FdirAction& a : f.actions) action_names.push_back(a.name);
  for (std::size_t i = 0; i < f.watches.size(); ++i) {
    const std::string pre = indexed("watches", i);
    FdirWatch& w = f.watches[i];
    watch_field(v, pre, w);
    check_watch_limit(v, pre, "field " + w.field + " of " + w.topic, w.unit);
    const std::string& action = v.text(pre + ".action");
    const auto a = std::find(action_names.begin(), action_names.end(), action);
    if (a == action_names.end()) {
      v.fail(pre + ".action", action_names.empty()
                                  ? "the name of an action, but the file has no actions"
                                  : "the name of an action of this file (" + joined(action_names) + ")");
    }
    w.action = static_cast<int>(a - action_names.begin());
  }
}

}  // namespace

FdirConfig load_fdir(const std::string& path) {
  const Doc d(path);
  const Values v = validated(d, FileKind::kFdir);
  FdirConfig f = detail::read_as<FdirConfig>(v);
  if (!(f.detection.fit_tolerance < 1.0)) v.fail("detection.fit_tolerance", "a number less than 1");
  if (!(f.detection.full_rate_fraction <= 1.0)) v.fail("detection.full_rate_fraction", "a number at most 1");
  unique_names(v, "actions");
  check_watches(v, f);
  return f;
}

namespace {

// ---------------------------------------------------------------- scenario rules

// A fault that would start after the run ends is a mistake in the file, not a no-op; ids are
// unique; each fault is acceptable for its surface's limits.
void check_faults(const Values& v, Scenario& s) {
  for (std::size_t i = 0; i < s.faults.size(); ++i) {
    const std::string pre = indexed("faults", i);
    ScheduledFault& f = s.faults[i];
    if (f.spec.id.empty()) f.spec.id = v.doc().path() + ":" + pre;
    if (!(f.spec.activation_s < s.duration_s)) v.fail(pre + ".at_s", "a time within the run [0, duration_s)");
    for (std::size_t j = 0; j < i && v.has(pre + ".id"); ++j) {
      if (s.faults[j].spec.id == f.spec.id) {
        v.doc().fail_msg(pre + ".id", "'" + f.spec.id + "' is already the id of " + indexed("faults", j));
      }
    }
    std::string why = validate_fault(f.spec, s.aircraft.limits[static_cast<std::size_t>(f.surface)]);
    if (!why.empty()) {
      v.doc().fail_msg(pre,
                       why.append(" (surface ").append(kSurfaceNames[static_cast<std::size_t>(f.surface)]).append(")"));
    }
  }
}

void check_timing(const Values& v, const Scenario& s) {
  if (s.step_s > s.duration_s) v.fail("step_s", "a step no longer than duration_s");
  // Bounded, so that Scenario::steps() (llround) is defined; an infinite ratio would also pass the
  // whole-number test below as NaN.
  if (!(s.duration_s / s.step_s <= 1e9)) v.fail("duration_s", "at most 1e9 steps of step_s");
  if (std::abs(s.duration_s / s.step_s - std::round(s.duration_s / s.step_s)) > 1e-6) {
    v.fail("duration_s", "a whole number of steps of step_s");
  }
}

void check_fdir(const Values& v, const Scenario& s) {
  if (v.has("fdir") && s.allocator.reconfiguration != Reconfiguration::kDetected) {
    if (s.fdir.response_allocator)
      v.fail("fdir", "an fdir preset without response.allocator, or reconfiguration: detected");
    for (const FdirAction& a : s.fdir.actions) {
      if (a.type == FdirActionType::kPark || a.type == FdirActionType::kSwitchAllocator)
        v.fail("fdir", "an fdir preset without park or switch_allocator actions (its action " + a.name +
                           "), or reconfiguration: detected");
    }
  }
  if (s.allocator.reconfiguration == Reconfiguration::kDetected && s.fdir.mode != FdirMode::kActive) {
    v.fail("reconfiguration", "truth or none, or an fdir preset in active mode");
  }
}

// Each change checked as the run will apply it: in step order, against the run as the changes before it
// left it.
void check_parameter_changes(const Values& v, Scenario& s) {
  Scenario tuned = s;
  for (std::size_t i = 0; i < s.parameter_changes.size(); ++i) {
    const std::string pre = indexed("parameter_changes", i);
    ParameterChange& c = s.parameter_changes[i];
    c.source = pre;
    if (c.step >= s.steps()) v.fail(pre + ".step", "a step of the run [0, " + std::to_string(s.steps()) + ")");
    if (i > 0 && c.step < s.parameter_changes[i - 1].step)
      v.fail(pre + ".step", "a step no earlier than the change before it (step order)");
    if (std::string why = tunable_key_problem(c.key); !why.empty()) v.doc().fail_msg(pre + ".key", why);
    try {
      c.value = tunable_value_of_yaml(c.key, v.node(pre + ".value"));
    } catch (const ConfigError& e) {
      v.doc().fail_msg(pre + ".value", e.what());
    }
    if (std::string why = check_tunable(c.key, c.value); !why.empty()) v.doc().fail_msg(pre + ".value", why);
    if (std::string why = s.parameters->check(tuned, c.key, c.value); !why.empty()) v.doc().fail_msg(pre, why);
    s.parameters->apply(tuned, c.key, c.value);
  }
}

}  // namespace

Scenario load_scenario(const std::string& path) {
  const Doc d(path);
  const Values v = validated(d, FileKind::kScenario);
  Scenario s = detail::read_as<Scenario>(v);
  s.source_file = path;
  check_fdir(v, s);
  check_timing(v, s);
  for (std::size_t i = 0; i < s.reference.steps().size(); ++i) {
    const ReferenceStep& st = s.reference.steps()[i];
    if (!(st.end_s > st.start_s)) v.fail(indexed("reference", i) + ".end_s", "a time after start_s");
  }
  check_faults(v, s);
  s.parameters = parameter_schema();
  check_parameter_changes(v, s);
  return s;
}

Scenario load_scenario(const std::string& path, std::vector<std::string>& files_read) {
  const detail::FileLog log;
  Scenario s = load_scenario(path);
  files_read = log.files();
  return s;
}

}  // namespace fcs::config
