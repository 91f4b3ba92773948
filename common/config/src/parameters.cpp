// The tunable keys of the schema tables, through the config tree (tree.hpp): a change is read into the
// scenario by the key's own binding, exactly as the loader reads that value from the file.
#include "fcs/config/parameters.hpp"

#include "binding.hpp"
#include "fcs/components.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/scenario.hpp"
#include "parameter_yaml.hpp"
#include "tree.hpp"
#include "validate.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace fcs::config {

namespace {

using schema::FileKind;
using schema::Key;
using schema::Type;
using Kind = TunableValue::Type;

// The service that owns the keys of a part of the tree (its first segment); the plant answers for the rest.
std::string owner_of_part(const std::string& key, bool run_has_fdir) {
  const std::string part = key.substr(0, key.find_first_of(".["));
  if (part == "controller") return "controller";
  if (part == "allocator") return "allocator";
  if (part == "reference") return "guidance";
  if (part == "fdir" && run_has_fdir) return "fdir";
  return "plant";
}

std::optional<Kind> kind_of_key(const Key& k) {
  switch (k.type) {
    case Type::kNumber:
      return Kind::kNumber;
    case Type::kInteger:
      return Kind::kInteger;
    case Type::kVector:
      return Kind::kNumbers;
    case Type::kPreset:
    case Type::kEnum:
      return Kind::kName;
    default:
      return std::nullopt;
  }
}

std::string range_of(const Key& k) {
  if (k.type == Type::kPreset) return "a preset of config/" + k.noun + "/";
  if (k.type == Type::kVector) {
    const std::string each = detail::range_text(k);
    return std::to_string(k.cols) + " numbers" + (each.empty() ? "" : ", " + each);
  }
  return detail::range_text(k);
}

std::string number_text(double v) { return detail::shortest(v); }

// The key, or why there is none to tune.
struct Found {
  tree::TreeKey tk;
  const Key* key = nullptr;
  std::string why;
};

Found find_tunable(const std::string& key) {
  Found f;
  const auto tk = tree::find(key);
  if (!tk) {
    f.why =
        "unknown key '" + key + "': the scenario's config tree has no such key (fcs-param list names the tunable ones)";
    return f;
  }
  f.tk = *tk;
  f.key = tk->key.key;
  const Key& k = *f.key;
  if (!tk->entry.empty()) {
    f.why = key + " names one entry of " + tk->preset + (tk->preset.empty() ? "" : ".") + tk->file_path +
            ": set the whole list";
  } else if (!k.run_time_tunable) {
    f.why = key +
            " is not tunable at run time: only gains, adaptation rates, allocator weights and preset, FDIR "
            "thresholds and watch limits, and the references are (not the model, the step or the loop's "
            "topology)";
  } else if (!kind_of_key(k)) {
    f.why = key + " is not a value";
  }
  return f;
}

// Type, unit and range, as every run checks them.
std::string check_value(const std::string& key, const Key& k, const TunableValue& v) {
  const Kind want = *kind_of_key(k);
  const bool fits = v.type == want || (want == Kind::kNumber && v.type == Kind::kInteger);
  if (!fits) return key + " takes " + tunable_type_text(want) + ", not " + tunable_type_text(v.type);
  if (v.unit != k.unit) {
    return key + (k.unit.empty() ? " has no unit" : " is in " + k.unit) + ", the value is given " +
           (v.unit.empty() ? "without one" : "in " + v.unit);
  }
  const auto outside = [&](double x) {
    return !std::isfinite(x) ||
           (k.type == Type::kInteger
                ? x != std::round(x) || x < static_cast<double>(k.min_integer) || x > static_cast<double>(k.max_integer)
                : !detail::within(k, x));
  };
  const std::string range = k.type == Type::kInteger    ? "a whole number " + detail::range_text(k)
                            : k.op == schema::Op::kNone ? "a finite number"
                                                        : "a finite number " + detail::bound_text(k);
  switch (v.type) {
    case Kind::kNumber:
    case Kind::kInteger:
      if (outside(v.number)) return key + " must be " + range + ", got " + number_text(v.number);
      break;
    case Kind::kNumbers:
      if (v.numbers.size() != k.cols) {
        return key + " takes " + std::to_string(k.cols) + " numbers, got " + std::to_string(v.numbers.size());
      }
      for (std::size_t i = 0; i < v.numbers.size(); ++i) {
        if (outside(v.numbers[i]))
          return key + "[" + std::to_string(i) + "] must be " + range + ", got " + number_text(v.numbers[i]);
      }
      break;
    case Kind::kName:
      if (v.name.empty() || v.name.find('/') != std::string::npos || v.name.find("..") != std::string::npos)
        return key + " takes a preset name (no path separators), got '" + v.name + "'";
      break;
  }
  return "";
}

const detail::PresetBound<Scenario>& preset_of(const tree::TreeKey& tk) {
  return dynamic_cast<const detail::PresetBound<Scenario>&>(detail::bound<Scenario>(*tk.preset_key.key));
}

// The tree path of a path in the key's file ("wls.type" of the allocator preset: "allocator.wls.type").
std::string in_tree(const tree::TreeKey& tk, const std::string& file_path) {
  return tk.preset.empty() ? file_path : tk.preset + "." + file_path;
}

// Entries of the list key `list_path` (a path in tk's file, without index) in `s`.
std::size_t list_size(const Scenario& s, const tree::TreeKey& tk, const std::string& list_path) {
  const auto r = detail::resolve(*tk.file, list_path);
  if (!r || r->key->type != Type::kList) throw std::logic_error("config parameters: " + list_path + " is not a list");
  if (tk.preset.empty()) return detail::bound<Scenario>(*r->key).size(s, r->at);
  return preset_of(tk).size_in(s, tk.preset_key.at, *r->key, r->at);
}

// The optional fdir preset is the one part of the tree a run may not have.
bool preset_in_run(const Scenario& s, const std::string& preset) { return preset != "fdir" || s.fdir.enabled(); }

// Whether the key is part of the run of `s`: its preset named, each list entry on its way there, and the
// `when` of the key and of each section it is in holding.
std::string part_of_run(const Scenario& s, const std::string& key, const tree::TreeKey& tk) {
  if (!preset_in_run(s, tk.preset)) {
    return key + ": the run has no fdir (its scenario names no fdir preset in active or passive mode)";
  }
  const std::vector<std::string> parts = tree::segments(tk.file_path);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    const std::vector<std::string> before(parts.begin(), parts.begin() + static_cast<std::ptrdiff_t>(i));
    const std::string parent = tree::joined(before);
    const auto open = part.find('[');
    const std::string name = open == std::string::npos ? part : part.substr(0, open);
    const std::string here = parent.empty() ? name : parent + "." + name;
    if (open != std::string::npos) {
      const std::size_t index = std::stoul(part.substr(open + 1));
      const std::size_t n = list_size(s, tk, here);
      if (index >= n) {
        return key + ": " + in_tree(tk, here) + " has " + std::to_string(n) + " entr" + (n == 1 ? "y" : "ies") +
               " in this run";
      }
    }
    const auto r = detail::resolve(*tk.file, here);
    if (!r || r->key->when_key.empty()) continue;
    const Key& k = *r->key;
    const std::string sibling = in_tree(tk, parent.empty() ? k.when_key : parent + "." + k.when_key);
    const auto st = tree::find(sibling);
    if (!st) continue;
    const std::string has = tree::written(s, *st).Scalar();
    bool holds = false;
    for (const std::string& w : k.when_values) holds = holds || w == has;
    if (!holds) {
      std::string values;
      for (const std::string& w : k.when_values) values += (values.empty() ? "" : " or ") + w;
      return key + " applies only when " + sibling + " is " + values + "; in this run it is " + has;
    }
  }
  return "";
}

// A watch's limit key fits its field's unit (fdir preset rule: the one the field's SI unit takes).
std::string watch_limit_fits(const Scenario& s, const std::string& key, const tree::TreeKey& tk, bool exact) {
  if (tk.preset != "fdir" || tk.file_path.rfind("watches[", 0) != 0) return "";
  const std::string leaf = schema::leaf_name(tk.key.key->path);
  if (leaf.rfind("limit", 0) != 0) return "";
  const FdirWatch& w = s.fdir.watches.at(tk.key.at.at(0));
  std::string unit = tk.key.key->unit;
  if (!exact && detail::in_degrees(*tk.key.key)) unit.replace(0, 3, "rad");
  if (unit == w.unit) return "";
  return key + ": watch " + w.name + " reads " + w.field + " of " + w.topic + ", " +
         (w.unit.empty() ? "which has no unit" : "in " + w.unit) + "; this limit key is " +
         (tk.key.key->unit.empty() ? "without unit" : "in " + tk.key.key->unit);
}

detail::Value value_for(const tree::TreeKey& tk, const TunableValue& v) {
  detail::Value out;
  out.key = tk.key.key;
  out.path = in_tree(tk, tk.file_path);
  out.at = tk.key.at;
  switch (v.type) {
    case Kind::kNumber:
    case Kind::kInteger:
      out.number = v.number;
      out.integer = std::llround(v.number);
      break;
    case Kind::kNumbers:
      out.numbers = v.numbers;
      break;
    case Kind::kName:
      out.text = v.name;
      break;
  }
  return out;
}

void apply_found(Scenario& s, const tree::TreeKey& tk, const TunableValue& v) {
  // Presets resolve beside the scenario's file, as when it was loaded.
  const detail::YamlDoc doc(s.source_file.empty() ? std::string("(scenario)") : s.source_file, YAML::Node());
  const detail::Values all(doc);
  const detail::Value value = value_for(tk, v);
  if (!tk.preset.empty()) return preset_of(tk).read_in(s, tk.preset_key.at, *tk.key.key, value, all);
  // A new allocator preset flies around faults from what the scenario says (its own key).
  const Reconfiguration reconfiguration = s.allocator.reconfiguration;
  detail::bound<Scenario>(*tk.key.key).read(s, value, all);
  s.allocator.reconfiguration = reconfiguration;
}

// The rules across keys a tuned value can break, and the component it tunes refusing it.
std::string accepted_by_run(const Scenario& t, const std::string& key, const std::string& owner) {
  if (!(t.fdir.detection.fit_tolerance < 1.0)) return key + ": fdir.detection.fit_tolerance must stay below 1";
  if (!(t.fdir.detection.full_rate_fraction <= 1.0))
    return key + ": fdir.detection.full_rate_fraction must stay at most 1";
  try {
    if (owner == "controller") make_controller(t);
    if (owner == "allocator") make_allocation_stage(t);
  } catch (const std::exception& e) {
    return key + ": the " + owner + " refuses it: " + e.what();
  }
  return "";
}

TunableValue value_of_node(const std::string& key, const Key& k, const YAML::Node& n) {
  TunableValue v;
  v.type = *kind_of_key(k);
  v.unit = k.unit;
  const auto number = [&](const YAML::Node& x) {
    const std::string& t = x.Scalar();
    double d = 0.0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), d);
    if (!x.IsScalar() || r.ec != std::errc() || r.ptr != t.data() + t.size())
      throw ConfigError(key + " takes " + tunable_type_text(v.type) + ", got '" + (x.IsScalar() ? t : "?") + "'");
    return d;
  };
  switch (v.type) {
    case Kind::kNumber:
    case Kind::kInteger:
      if (!n.IsScalar()) throw ConfigError(key + " takes " + std::string(tunable_type_text(v.type)) + ", got a list");
      v.number = number(n);
      if (v.type == Kind::kInteger && v.number != std::round(v.number))
        throw ConfigError(key + " takes a whole number, got '" + n.Scalar() + "'");
      break;
    case Kind::kNumbers:
      if (!n.IsSequence()) throw ConfigError(key + " takes a list of " + std::to_string(k.cols) + " numbers");
      for (std::size_t i = 0; i < n.size(); ++i) v.numbers.push_back(number(n[i]));
      break;
    case Kind::kName:
      if (!n.IsScalar()) throw ConfigError(key + " takes a name, got a list");
      v.name = n.Scalar();
      break;
  }
  return v;
}

class SchemaParameters final : public ParameterSchema {
 public:
  std::vector<TunableKey> keys(const Scenario& s) const override {
    std::vector<TunableKey> out;
    const schema::FileSchema& scenario = schema::file_schema(FileKind::kScenario);
    for (const Key& k : scenario.keys) {
      if (k.run_time_tunable) expand(s, "", k, out);
    }
    for (const Key& pk : scenario.keys) {
      if (pk.type != Type::kPreset) continue;
      const auto* preset = dynamic_cast<const detail::PresetBound<Scenario>*>(pk.binding.get());
      if (preset == nullptr || !preset_in_run(s, pk.path)) continue;
      for (const Key& k : schema::file_schema(preset->kind()).keys) {
        if (k.run_time_tunable) expand(s, pk.path + ".", k, out);
      }
    }
    return out;
  }

  std::string owner(const Scenario& s, const std::string& key) const override {
    return owner_of_part(key, s.fdir.enabled());
  }

  std::string check(const Scenario& s, const std::string& key, const TunableValue& v) const override {
    const Found f = find_tunable(key);
    if (!f.why.empty()) return f.why;
    if (std::string why = check_value(key, *f.key, v); !why.empty()) return why;
    if (std::string why = part_of_run(s, key, f.tk); !why.empty()) return why;
    if (std::string why = watch_limit_fits(s, key, f.tk, false); !why.empty()) return why;
    Scenario t = s;
    try {
      apply_found(t, f.tk, v);
    } catch (const ConfigError& e) {
      return key + ": " + e.what();
    }
    return accepted_by_run(t, key, owner(s, key));
  }

  void apply(Scenario& s, const std::string& key, const TunableValue& v) const override {
    const Found f = find_tunable(key);
    if (!f.why.empty()) throw std::invalid_argument(f.why);
    apply_found(s, f.tk, v);
  }

  TunableValue value(const Scenario& s, const std::string& key) const override {
    const Found f = find_tunable(key);
    if (!f.why.empty()) throw std::invalid_argument(f.why);
    return value_of_node(key, *f.key, tree::written(s, f.tk));
  }

 private:
  // The concrete keys of `k` (its file's keys are under `prefix` in the tree) in the run of `s`.
  void expand(const Scenario& s, const std::string& prefix, const Key& k, std::vector<TunableKey>& out) const {
    std::vector<std::string> paths = {k.path};
    const auto list = k.path.find("[]");
    if (list != std::string::npos) {
      if (k.path.find("[]", list + 2) != std::string::npos)
        throw std::logic_error("config parameters: " + k.path + ": lists in lists are not tunable");
      const auto probe = tree::find(prefix + k.path.substr(0, list) + "[0]" + k.path.substr(list + 2));
      if (!probe) return;
      const std::size_t n = list_size(s, *probe, k.path.substr(0, list));
      paths.clear();
      for (std::size_t i = 0; i < n; ++i)
        paths.push_back(k.path.substr(0, list) + "[" + std::to_string(i) + "]" + k.path.substr(list + 2));
    }
    for (const std::string& p : paths) {
      const std::string key = prefix + p;
      const auto tk = tree::find(key);
      if (!tk || !part_of_run(s, key, *tk).empty() || !watch_limit_fits(s, key, *tk, true).empty()) continue;
      out.push_back({key, owner(s, key), *kind_of_key(k), k.unit, range_of(k), k.meaning});
    }
  }
};

}  // namespace

std::shared_ptr<const ParameterSchema> parameter_schema() {
  static const std::shared_ptr<const ParameterSchema> schema = std::make_shared<SchemaParameters>();
  return schema;
}

std::optional<TunableKey> schema_key(const std::string& key) {
  const auto tk = tree::find(key);
  if (!tk) return std::nullopt;
  const Key& k = *tk->key.key;
  const auto kind = kind_of_key(k);
  return TunableKey{key, owner_of_part(key, true), kind.value_or(Kind::kName), k.unit, range_of(k), k.meaning};
}

TunableValue tunable_value_of_text(const std::string& key, const std::string& text) {
  const Found f = find_tunable(key);
  if (!f.why.empty()) throw ConfigError(f.why);
  std::string t = text;
  // "1,2,3" as well as "[1, 2, 3]" for a list.
  if (f.key->type == Type::kVector && (t.empty() || t.front() != '[')) t = "[" + t + "]";
  YAML::Node n;
  try {
    n = YAML::Load(t);
  } catch (const YAML::Exception&) {
    throw ConfigError(key + " takes " + std::string(tunable_type_text(*kind_of_key(*f.key))) + ", got '" + text + "'");
  }
  return value_of_node(key, *f.key, n);
}

std::string check_tunable(const std::string& key, const TunableValue& v) {
  const Found f = find_tunable(key);
  if (!f.why.empty()) return f.why;
  return check_value(key, *f.key, v);
}

std::string tunable_key_problem(const std::string& key) { return find_tunable(key).why; }

std::vector<std::string> tunable_preset_dirs() {
  std::vector<std::string> dirs;
  const auto note = [&](const Key& k) {
    if (k.run_time_tunable && k.type == Type::kPreset && std::find(dirs.begin(), dirs.end(), k.noun) == dirs.end())
      dirs.push_back(k.noun);
  };
  const schema::FileSchema& scenario = schema::file_schema(FileKind::kScenario);
  for (const Key& k : scenario.keys) note(k);
  for (const Key& pk : scenario.keys) {
    if (pk.type != Type::kPreset) continue;
    const auto* preset = dynamic_cast<const detail::PresetBound<Scenario>*>(pk.binding.get());
    if (preset == nullptr) continue;
    for (const Key& k : schema::file_schema(preset->kind()).keys) note(k);
  }
  return dirs;
}

TunableValue tunable_value_of_yaml(const std::string& key, const YAML::Node& node) {
  const Found f = find_tunable(key);
  if (!f.why.empty()) throw ConfigError(f.why);
  return value_of_node(key, *f.key, node);
}

}  // namespace fcs::config
