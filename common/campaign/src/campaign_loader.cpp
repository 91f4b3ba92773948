// Campaign files (config/campaigns/*.yaml): validated against the campaign table
// (campaign_schema.cpp) and read through its bindings like every config file, then the rules
// across keys. A dispersed parameter resolves to keys of the base scenario's config tree
// (config/src/tree.hpp): the table of those keys bounds what it may draw and says where it lands.
#include "fcs/campaign/campaign.hpp"

#include "binding.hpp"
#include "fcs/campaign/random.hpp"
#include "fcs/config/loader.hpp"
#include "tree.hpp"
#include "validate.hpp"
#include "yaml_doc.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

namespace fcs::campaign {

namespace {

namespace fs = std::filesystem;
namespace tree = config::tree;
using config::ConfigError;
using ConfigValue = config::detail::Value;
using config::detail::Values;
using config::schema::Key;
using config::schema::Op;
using Doc = config::detail::YamlDoc;

// The smallest share of a normal distribution its bounds must keep (rejection sampling's cost).
constexpr double kMinNormalMass = 0.01;

std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ConfigError(path + ": cannot open file");
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

std::string fmt_g(double v, int digits = 6) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string list_names(const std::vector<std::string>& names, const char* separator = ", ") {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : separator) + n;
  return out;
}

// ---- distributions

Distribution distribution_of(const ConfigValue& v) {
  Distribution d;
  d.of_names = !v.key->values.empty();
  d.names = v.names;
  d.min = v.min;
  d.max = v.max;
  d.mean = v.mean;
  d.sigma = v.sigma;
  if (v.distribution == "fixed") {
    d.kind = DistributionKind::kFixed;
    if (d.of_names) d.weights = {1.0};
  } else if (v.distribution == "uniform") {
    d.kind = DistributionKind::kUniform;
  } else if (v.distribution == "normal") {
    d.kind = DistributionKind::kNormal;
  } else {
    d.kind = DistributionKind::kChoice;
    d.values = v.numbers;
    d.weights = v.weights;
  }
  return d;
}

// A normal distribution's bounds keep enough of it for rejection sampling.
void check_normal_mass(const Doc& d, const ConfigValue& v) {
  if (v.distribution != "normal") return;
  const double mass = normal_mass(v.mean, v.sigma, v.min, v.max);
  if (!(mass >= kMinNormalMass)) {
    d.fail_msg(v.path, "expected bounds [min, max] that hold at least 1 % of the normal distribution (they hold " +
                           fmt_g(100.0 * mass, 3) + " %)");
  }
}

// Every number of the distribution's support must satisfy ok.
template <class Ok>
void check_support(const Doc& d, const ConfigValue& v, const std::string& expected, Ok ok) {
  for (const ConfigValue::Point& p : v.support) {
    if (!ok(p.value)) d.fail(p.key, expected, p.node);
  }
}

// The smallest and the largest number the distribution can draw.
std::pair<double, double> support_range(const ConfigValue& v) {
  double lo = v.support.front().value, hi = lo;
  for (const auto& p : v.support) {
    lo = std::min(lo, p.value);
    hi = std::max(hi, p.value);
  }
  return {lo, hi};
}

// The support within the bound the schema gives the key it draws (`what` names the key).
void check_key_bound(const Doc& d, const ConfigValue& v, const Key& k, const std::string& what, bool negated) {
  if (k.op == Op::kNone) return;
  const std::string why = " (the bound of " + what + (k.bound_note.empty() ? "" : ": " + k.bound_note) + ")";
  const std::string expected =
      (negated ? "a number whose negative is " : "a number ") + config::detail::bound_text(k) + why;
  check_support(d, v, expected, [&k, negated](double x) { return config::detail::within(k, negated ? -x : x); });
}

// ---- what a campaign may disperse

// A parameter's name, "<noun>" standing for a name of a section or an entry (each given, or `*`
// for every one), "x[<i>]" for an entry of list x; and the keys of the base scenario's tree it
// sets, with the same placeholders (a `*` of a target: every name there).
struct Dispersible {
  const char* name;
  std::vector<std::pair<const char*, Setting::How>> sets;  // empty: the key the name names
  const char* range;                                       // a derived parameter's own range (> 0), when it has one
};

const std::vector<Dispersible>& dispersible() {
  using H = Setting::How;
  const char* const kScale = "a factor on the nominal effectiveness; a scale cannot change its sign";
  static const std::vector<Dispersible> all = {
      {"aircraft.Z_gamma_si.<row>.<surface>", {}, nullptr},
      {"aircraft.Z_gamma_scale.<row>.<surface>", {{"aircraft.Z_gamma_si.<row>.<surface>", H::kScaled}}, kScale},
      {"aircraft.Z_gamma_scale.<row>", {{"aircraft.Z_gamma_si.<row>.*", H::kScaled}}, kScale},
      {"aircraft.uncertainty_f_delta.gain", {}, nullptr},
      {"aircraft.uncertainty_f_delta.yaw_factor", {}, nullptr},
      {"aircraft.disturbance_d.gain_rad", {}, nullptr},
      {"aircraft.disturbance_d.weights.<surface>", {}, nullptr},
      {"aircraft.surfaces.<surface>.rate_limit_deg_s", {}, nullptr},
      {"aircraft.surfaces.<surface>.position_min_deg", {}, nullptr},
      {"aircraft.surfaces.<surface>.position_max_deg", {}, nullptr},
      {"actuator.slope", {}, nullptr},
      {"actuator.dead_zone_width_rad",
       {{"actuator.dead_zone_right_rad", H::kValue}, {"actuator.dead_zone_left_rad", H::kValue}},
       nullptr},
      {"actuator.dead_zone_right_rad", {}, nullptr},
      {"actuator.dead_zone_left_rad", {}, nullptr},
      {"actuator.backlash_gap_rad",
       {{"actuator.backlash_right_rad", H::kValue}, {"actuator.backlash_left_rad", H::kNegated}},
       nullptr},
      {"actuator.backlash_right_rad", {}, nullptr},
      {"actuator.backlash_left_rad", {}, nullptr},
      {"initial_state.alpha_deg", {}, nullptr},
      {"initial_state.beta_deg", {}, nullptr},
      {"initial_state.p_deg_s", {}, nullptr},
      {"initial_state.q_deg_s", {}, nullptr},
      {"initial_state.r_deg_s", {}, nullptr},
      {"reference[<i>].value_deg", {}, nullptr},
      {"reference[<i>].value_deg_s", {}, nullptr},
  };
  return all;
}

bool is_placeholder(const std::string& segment) { return segment.size() > 2 && segment.front() == '<'; }

// A list index of a name: "reference[12]" against "reference[<i>]".
bool index_matches(const std::string& pattern, const std::string& segment) {
  const auto open = pattern.find("[<");
  if (open == std::string::npos || segment.compare(0, open + 1, pattern, 0, open + 1) != 0) return false;
  const std::string digits = segment.substr(open + 1, segment.size() - open - 2);
  return segment.back() == ']' && !digits.empty() && digits.size() <= 6 &&
         std::all_of(digits.begin(), digits.end(), [](unsigned char ch) { return std::isdigit(ch) != 0; });
}

// The name against a pattern: what each placeholder stands for, or false.
bool match(const std::string& pattern, const std::string& name, std::map<std::string, std::string>& bound) {
  const std::vector<std::string> p = tree::segments(pattern), n = tree::segments(name);
  if (p.size() != n.size()) return false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (is_placeholder(p[i])) {
      if (n[i].empty()) return false;
      bound[p[i]] = n[i];
    } else if (p[i].find("[<") != std::string::npos) {
      if (!index_matches(p[i], n[i])) return false;
      bound[p[i]] = n[i];
    } else if (p[i] != n[i]) {
      return false;
    }
  }
  return true;
}

std::string substituted(const std::string& pattern, const std::map<std::string, std::string>& bound) {
  std::vector<std::string> p = tree::segments(pattern);
  for (std::string& s : p) {
    const auto it = bound.find(s);
    if (it != bound.end()) s = it->second;
  }
  return tree::joined(p);
}

// The names a `*` after `prefix` stands for: those of the sections `prefix` holds, or of the next
// entry of the vector or matrix key it is or is in.
std::vector<std::string> names_after(const std::vector<std::string>& prefix) {
  for (std::size_t back = 0; back <= prefix.size(); ++back) {
    const std::vector<std::string> head(prefix.begin(), prefix.end() - static_cast<std::ptrdiff_t>(back));
    const auto k = tree::find(tree::joined(head));
    if (!k || !k->entry.empty()) continue;
    const Key& key = *k->key.key;
    if (back == 0 && key.type == config::schema::Type::kNamedSections) return key.values;
    if (back < key.entry_names.size()) return key.entry_names[back];
    return {};
  }
  return {};
}

// Every key of the tree a path with `*` segments names, in order.
void expand(const std::vector<std::string>& parts, std::vector<std::string>& prefix, std::vector<std::string>& out) {
  if (prefix.size() == parts.size()) {
    const std::string path = tree::joined(prefix);
    if (tree::find(path)) out.push_back(path);
    return;
  }
  const std::string& part = parts[prefix.size()];
  for (const std::string& name : part == "*" ? names_after(prefix) : std::vector<std::string>{part}) {
    prefix.push_back(name);
    expand(parts, prefix, out);
    prefix.pop_back();
  }
}

std::vector<std::string> expanded(const std::string& path) {
  std::vector<std::string> out, prefix;
  expand(tree::segments(path), prefix, out);
  return out;
}

}  // namespace

std::vector<std::string> dispersible_parameters() {
  std::vector<std::string> out;
  for (const Dispersible& d : dispersible()) out.emplace_back(d.name);
  return out;
}

namespace {

// "<row> is alpha, beta, p, q, r or *; ...": the names each placeholder of the parameters takes.
std::string placeholder_names() {
  std::vector<std::string> said, out;
  for (const Dispersible& d : dispersible()) {
    const std::string target = d.sets.empty() ? d.name : d.sets.front().first;
    std::vector<std::string> prefix;
    for (const std::string& segment : tree::segments(target)) {
      if (!is_placeholder(segment)) {
        prefix.push_back(segment.find("[<") == std::string::npos ? segment
                                                                 : segment.substr(0, segment.find('[')) + "[0]");
        continue;
      }
      const std::vector<std::string> names = names_after(prefix);
      if (names.empty()) break;
      if (std::find(said.begin(), said.end(), segment) == said.end()) {
        said.push_back(segment);
        out.push_back(segment + " is " + list_names(names) + " or *");
      }
      prefix.push_back(names.front());
    }
  }
  out.emplace_back("<i> the index of an entry of the base scenario's list");
  return list_names(out, "; ");
}

}  // namespace

namespace {

// One entry of dispersions: the parameters it names (one per name a `*` stands for), each with the
// keys it sets; empty when the name is none of the dispersible ones.
std::vector<Parameter> parameters_of(const std::string& name, const std::string& key, const Dispersible*& which) {
  for (const Dispersible& d : dispersible()) {
    std::map<std::string, std::string> bound;
    if (!match(d.name, name, bound)) continue;
    which = &d;
    const auto sets =
        d.sets.empty() ? std::vector<std::pair<const char*, Setting::How>>{{d.name, Setting::How::kValue}} : d.sets;
    // The name's own placeholders (those a `*` may stand for) make the parameters, in order; a
    // target's further `*`, the keys each sets.
    std::vector<std::string> own;
    for (const std::string& s : tree::segments(d.name)) {
      if (is_placeholder(s)) own.push_back(s);
    }
    std::vector<Parameter> out;
    std::map<std::string, std::size_t> index;  // concrete name -> its parameter
    for (const auto& [target, how] : sets) {
      const std::string pattern = substituted(target, bound);
      const std::vector<std::string> target_parts = tree::segments(target);
      for (const std::string& concrete : expanded(pattern)) {
        // What the name's placeholders stand for in this key: its segments where the target has them.
        const std::vector<std::string> parts = tree::segments(concrete);
        std::map<std::string, std::string> here;
        for (std::size_t i = 0; i < target_parts.size() && i < parts.size(); ++i) {
          if (is_placeholder(target_parts[i])) here[target_parts[i]] = parts[i];
        }
        for (const auto& [placeholder, value] : bound) {
          if (!is_placeholder(placeholder)) here[placeholder] = value;
        }
        const std::string param = substituted(d.name, here);
        auto at = index.find(param);
        if (at == index.end()) {
          at = index.emplace(param, out.size()).first;
          Parameter p;
          p.name = param;
          p.key = key;
          out.push_back(std::move(p));
        }
        out[at->second].sets.push_back({concrete, how, std::make_shared<const tree::TreeKey>(*tree::find(concrete))});
      }
    }
    return out;
  }
  return {};
}

}  // namespace

namespace {

// A campaign or variant name: letters, digits, '-' and '_' (it names files, columns and directories).
bool is_file_name(const std::string& name) {
  return std::all_of(name.begin(), name.end(),
                     [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_'; });
}

// The aircraft and actuator files of the base scenario, <config root>/services.yaml, and no base
// fault with an id of the drawn ones.
void check_base_scenario(const Values& v, const fs::path& root, Campaign& c) {
  const Doc base(c.base_scenario_file);
  const Values bv = config::detail::validate(base, config::schema::file_schema(config::schema::FileKind::kScenario));
  c.aircraft_file = config::detail::preset_path(bv, bv.at("aircraft"));
  c.actuator_file = config::detail::preset_path(bv, bv.at("actuator"));
  for (std::size_t i = 0; i < c.base.faults.size(); ++i) {
    if (c.base.faults[i].spec.id.rfind("campaign-fault-", 0) == 0) {
      v.doc().fail_msg("base_scenario", "its faults[" + std::to_string(i) + "] has the id '" +
                                            c.base.faults[i].spec.id +
                                            "', which the campaign's drawn faults use (campaign-fault-<k>)");
    }
  }
  if (fs::exists(root / "services.yaml")) c.services_file = (root / "services.yaml").string();
}

// duration_s, when given: a whole number of the base scenario's steps.
void check_duration(const Values& v, const Campaign& c) {
  if (!c.duration_s) return;
  const double n = *c.duration_s / c.base.step_s;
  if (!(n <= 1e9)) v.fail("duration_s", "at most 1e9 steps of the base scenario's step_s");
  if (std::abs(n - std::round(n)) > 1e-6 || n < 1.0) {
    v.fail("duration_s", "a whole number of steps of the base scenario's step_s (" + fmt_g(c.base.step_s) + " s)");
  }
}

// A variant of an fdir campaign flies with FDIR; an fdir preset that changes the allocator needs the
// allocator to reconfigure from detection (as a scenario's fdir key does). The allocator presets
// the fdir preset names are inputs of the runs.
void check_variant_fdir(const Values& v, const std::string& pre, CampaignKind kind, Variant& var) {
  const std::string key = pre + ".fdir";
  if (kind == CampaignKind::kFdir && !var.fdir_config.enabled()) {
    v.doc().fail_msg(key,
                     "a campaign of kind fdir flies every variant with FDIR: give the variant an fdir preset "
                     "(the base scenario has " +
                         (var.fdir.empty() ? std::string("none") : "'" + var.fdir + "', disabled") + ")");
  }
  if (var.fdir.empty()) return;
  const bool detected = var.reconfiguration == Reconfiguration::kDetected;
  const YAML::Node preset = YAML::LoadFile(var.fdir_file);
  const fs::path allocators = fs::path(var.fdir_file).parent_path().parent_path() / "allocators";
  if (preset["response"] && preset["response"]["allocator"]) {
    if (!detected)
      v.doc().fail_msg(key,
                       "its fdir preset switches the allocator (response.allocator): needs "
                       "reconfiguration: detected");
    var.fdir_allocator_files.push_back((allocators / (preset["response"]["allocator"].Scalar() + ".yaml")).string());
  }
  for (const FdirAction& a : var.fdir_config.actions) {
    const bool changes_allocator = a.type == FdirActionType::kPark || a.type == FdirActionType::kSwitchAllocator;
    if (changes_allocator && !detected) {
      v.doc().fail_msg(key, "its fdir preset's action " + a.name +
                                " (park or switch_allocator) needs "
                                "reconfiguration: detected");
    }
    if (a.allocator) var.fdir_allocator_files.push_back((allocators / (a.allocator->name + ".yaml")).string());
  }
}

// Each variant named once, its presets the base scenario's where it names none.
void complete_variants(const Values& v, const fs::path& root, Campaign& c) {
  for (std::size_t i = 0; i < c.variants.size(); ++i) {
    const std::string pre = "variants[" + std::to_string(i) + "]";
    Variant& var = c.variants[i];
    if (!is_file_name(var.name)) {
      v.fail(pre + ".name", "a name of letters, digits, '-' and '_' (it names columns and directories)");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (c.variants[j].name == var.name)
        v.doc().fail_msg(pre + ".name",
                         "'" + var.name + "' is already the name of variants[" + std::to_string(j) + "]");
    }
    if (!v.has(pre + ".controller")) {
      var.controller = c.base.controller.name;
      var.controller_file = (root / "controllers" / (var.controller + ".yaml")).string();
      var.controller_config = c.base.controller;
    }
    if (!v.has(pre + ".allocator")) {
      var.allocator = c.base.allocator.name;
      var.allocator_file = (root / "allocators" / (var.allocator + ".yaml")).string();
      var.allocator_config = c.base.allocator;
    }
    if (!v.has(pre + ".fdir")) {
      var.fdir_config = c.base.fdir;
      var.fdir = c.base.fdir.name;
      if (!var.fdir.empty()) var.fdir_file = (root / "fdir" / (var.fdir + ".yaml")).string();
    }
    var.fdir_config.name = var.fdir;
    if (!v.has(pre + ".reconfiguration")) {
      var.reconfiguration = c.base.allocator.reconfiguration;
    } else if (var.reconfiguration == Reconfiguration::kDetected && var.fdir_config.mode != FdirMode::kActive) {
      v.fail(pre + ".reconfiguration",
             "none or truth, or an fdir preset (the variant's or the base scenario's) in "
             "active mode");
    }
    check_variant_fdir(v, pre, c.kind, var);
    var.controller_config.name = var.controller;
    var.allocator_config.name = var.allocator;
    var.allocator_config.reconfiguration = var.reconfiguration;
  }
}

// ---- dispersions

using Parsed = std::vector<std::pair<Parameter, const ConfigValue*>>;

// The key a setting sets is in the base scenario: its list entries exist, and the choice that
// brings it (a `when`) is the base's.
void check_in_base(const Doc& d, const Parameter& p, const tree::TreeKey& k, const Scenario& base) {
  std::size_t from = 0;
  while ((from = k.path.find('[', from)) != std::string::npos) {
    const std::string list = k.path.substr(0, from);
    const std::size_t i = std::stoul(k.path.substr(from + 1));
    const auto lk = tree::find(list);
    const std::size_t n = lk ? tree::entries(base, *lk) : 0;
    if (i >= n) {
      std::string why = "the base scenario's ";
      why.append(list).append(" has ").append(std::to_string(n)).append(" entries");
      if (n > 0)
        why.append(" (")
            .append(list)
            .append("[0] to ")
            .append(list)
            .append("[")
            .append(std::to_string(n - 1))
            .append("])");
      d.fail_msg(p.key, why);
    }
    ++from;
  }
  const Key& key = *k.key.key;
  if (key.when_key.empty()) return;
  const std::string parent = config::schema::parent_path(k.path);
  const std::string sibling = (parent.empty() ? "" : parent + ".") + key.when_key;
  const std::string has = tree::written(base, *tree::find(sibling)).Scalar();
  if (std::find(key.when_values.begin(), key.when_values.end(), has) != key.when_values.end()) return;
  const std::string owner = k.preset.empty() ? "the base scenario's " + parent
                                             : "the base scenario's " + k.preset + " preset '" +
                                                   tree::written(base, *tree::find(k.preset)).Scalar() + "'";
  d.fail_msg(p.key, owner + " has " + key.when_key + " " + has + ": it has no " + config::schema::leaf_name(k.path) +
                        " to disperse (" + key.when_key + " " + list_names(key.when_values, " or ") + " has)");
}

// The tree key of a setting, as the schema path docs and messages name
// ("aircraft.surfaces.<surface>.rate_limit_deg_s").
std::string declared_path(const tree::TreeKey& k) { return (k.preset.empty() ? "" : k.preset + ".") + k.key.key->path; }

// Every entry of dispersions: its parameters, their supports in range, each in the base scenario.
Parsed read_dispersions(const Values& v, const Campaign& c) {
  Parsed parsed;
  if (!v.has("dispersions")) return parsed;
  const std::string prefix = "dispersions.";
  for (const std::string& path : v.order()) {
    if (path.rfind(prefix, 0) != 0) continue;
    const ConfigValue& dist = v.at(path);
    const Dispersible* which = nullptr;
    const std::vector<Parameter> params = parameters_of(path.substr(prefix.size()), path, which);
    if (params.empty()) {
      v.doc().fail_msg(path, "not a parameter that can be dispersed (known: " + list_names(dispersible_parameters()) +
                                 "; " + placeholder_names() + ")");
    }
    check_normal_mass(v.doc(), dist);
    if (which->range != nullptr) {
      check_support(v.doc(), dist, std::string("a number > 0 (") + which->range + ")",
                    [](double x) { return x > 0.0; });
    }
    for (const Parameter& p : params) {
      for (const Setting& s : p.sets) {
        const tree::TreeKey& k = *s.tree;
        if (s.how != Setting::How::kScaled) {
          check_key_bound(v.doc(), dist, *k.key.key, declared_path(k), s.how == Setting::How::kNegated);
        }
        check_in_base(v.doc(), p, k, c.base);
      }
      Parameter q = p;
      q.distribution = distribution_of(dist);
      parsed.emplace_back(std::move(q), &dist);
    }
  }
  return parsed;
}

// No number of the tree set by two parameters.
void check_overlaps(const Doc& d, const Parsed& parsed) {
  std::map<std::string, std::string> owners;  // tree key -> parameter key
  for (const auto& entry : parsed) {
    const Parameter& p = entry.first;
    for (const Setting& s : p.sets) {
      const auto [owner, fresh] = owners.emplace(s.key, p.key);
      if (!fresh) d.fail_msg(p.key, "sets " + s.key + ", which '" + owner->second + "' already sets");
    }
  }
}

// The position range every run of the campaign keeps for a surface: the nominal limits narrowed by
// dispersed ones (the largest lower limit, the smallest upper limit any run can draw).
struct InnerLimits {
  double lo_rad, hi_rad;
};

// The position range every run keeps for each surface; it must hold the failsafe position.
std::array<InnerLimits, kSurfaces> inner_limits(const Doc& d, const Parsed& parsed, const Scenario& b) {
  std::array<InnerLimits, kSurfaces> inner{};
  for (int s = 0; s < kSurfaces; ++s) {
    const auto si = static_cast<std::size_t>(s);
    const std::string surface(kSurfaceNames[si]);
    const std::string key = "aircraft.surfaces." + surface + ".";
    inner[si] = {b.aircraft.limits[si].position_min_rad, b.aircraft.limits[si].position_max_rad};
    std::string lo_key, hi_key;
    for (const auto& [p, dist] : parsed) {
      for (const Setting& set : p.sets) {
        if (set.key == key + "position_min_deg") {
          inner[si].lo_rad = support_range(*dist).second * kRadPerDeg;
          lo_key = p.key;
        } else if (set.key == key + "position_max_deg") {
          inner[si].hi_rad = support_range(*dist).first * kRadPerDeg;
          hi_key = p.key;
        }
      }
    }
    const double fs_pos = b.aircraft.limits[si].failsafe_position_rad;
    if (!(inner[si].hi_rad > inner[si].lo_rad)) {
      d.fail_msg(lo_key.empty() ? hi_key : lo_key,
                 "lets " + surface + "'s position_max_deg fall to or below its position_min_deg");
    }
    if (fs_pos < inner[si].lo_rad || fs_pos > inner[si].hi_rad) {
      d.fail_msg(lo_key.empty() ? hi_key : lo_key, "lets " + surface + "'s failsafe position (" +
                                                       fmt_g(fs_pos * kDegPerRad) +
                                                       " deg) fall outside its position limits");
    }
  }
  return inner;
}

// ---- faults

// The scenario's fault keys, whose table a drawn fault's fields follow.
const Key& scenario_fault_key(const std::string& key) {
  return *config::schema::find_key(config::schema::file_schema(config::schema::FileKind::kScenario),
                                   "faults[0]." + key);
}

// The fault types that read a key of faults (every type: empty), from its `when`.
std::vector<std::string> users_of(const Key& k) {
  return k.when_key == "type" ? k.when_values : std::vector<std::string>{};
}

// The limits and travel every candidate surface of a fault keeps in every run.
struct CandidateReach {
  double lo = -1e300, hi = 1e300, travel = 1e300;
};

CandidateReach candidate_reach(const std::vector<std::string>& surfaces,
                               const std::array<InnerLimits, kSurfaces>& inner) {
  CandidateReach reach;
  for (const auto& n : surfaces) {
    const InnerLimits& l = inner[static_cast<std::size_t>(surface_index(n))];
    reach.lo = std::max(reach.lo, l.lo_rad);
    reach.hi = std::min(reach.hi, l.hi_rad);
    reach.travel = std::min(reach.travel, l.hi_rad - l.lo_rad);
  }
  return reach;
}

// Whether the optional key of a fault is given: missing is refused when a drawn type needs it,
// given when no drawn type reads it.
bool fault_key_given(const Values& v, const std::string& path, const Key& k, const std::vector<std::string>& types) {
  const std::vector<std::string> users = users_of(k);
  bool used = users.empty();
  for (const std::string& t : types) used = used || std::find(users.begin(), users.end(), t) != users.end();
  if (!v.has(path)) {
    for (const std::string& t : types) {
      if (k.required && (users.empty() || std::find(users.begin(), users.end(), t) != users.end())) {
        std::string why = v.doc().path();
        why.append(": key '").append(path).append("' is missing (a ").append(t).append(" fault needs it)");
        throw ConfigError(why);
      }
    }
    return false;
  }
  if (!used) {
    throw ConfigError(v.doc().path() + ": key '" + path + "' is not used by any of the fault types drawn (" +
                      list_names(types) + ")");
  }
  return true;
}

// What validate_fault asks of a fault's magnitudes, for the candidate surfaces and the drawn types.
void check_fault_limits(const Doc& d, const std::string& key, const ConfigValue& dist,
                        const std::vector<std::string>& types, const CandidateReach& reach) {
  const double lo = reach.lo, hi = reach.hi;
  const double travel_deg = reach.travel * kDegPerRad;
  if (key == "angle_deg") {
    check_support(d, dist,
                  "an angle within every candidate surface's limits [" + fmt_g(lo * kDegPerRad) + ", " +
                      fmt_g(hi * kDegPerRad) + "] deg",
                  [lo, hi](double x) { return x * kRadPerDeg >= lo && x * kRadPerDeg <= hi; });
  } else if (key == "factor") {
    if (std::find(types.begin(), types.end(), fault_type_name(FaultType::kRateDegradation)) != types.end()) {
      check_support(d, dist, "a factor in (0, 1] (rate_degradation)", [](double x) { return x > 0.0 && x <= 1.0; });
    } else {
      check_support(d, dist, "a factor in [0, 1] (loss_of_effectiveness)",
                    [](double x) { return x >= 0.0 && x <= 1.0; });
    }
  } else if (key == "bias_deg") {
    check_support(d, dist, "a bias no larger than every candidate surface's travel (" + fmt_g(travel_deg) + " deg)",
                  [travel_deg](double x) { return std::abs(x) <= travel_deg; });
  } else if (key == "growth_deg" || key == "amplitude_deg") {
    check_support(d, dist, "a width in [0, " + fmt_g(travel_deg) + "] deg (every candidate surface's travel)",
                  [travel_deg](double x) { return x >= 0.0 && x <= travel_deg; });
  }
}

Parameter fault_parameter(const std::string& pre, std::size_t i, const std::string& key, const ConfigValue& dist) {
  Parameter p;
  p.name = pre + "." + key;
  p.key = p.name;
  p.fault = static_cast<int>(i);
  p.fault_key = key;
  for (const std::string& t : users_of(scenario_fault_key(key))) p.read_by.push_back(*fault_type_from_name(t));
  p.distribution = distribution_of(dist);
  return p;
}

// faults[i]: one parameter per key given, appended to c.parameters (surface, type and at_s first).
void read_fault(const Values& v, std::size_t i, const std::array<InnerLimits, kSurfaces>& inner, Campaign& c) {
  const std::string pre = "faults[" + std::to_string(i) + "]";
  const ConfigValue& surface = v.at(pre + ".surface");
  const ConfigValue& type = v.at(pre + ".type");
  const std::vector<std::string>& types = type.names;
  const CandidateReach reach = candidate_reach(surface.names, inner);
  const double duration = c.duration();
  c.parameters.push_back(fault_parameter(pre, i, "surface", surface));
  c.parameters.push_back(fault_parameter(pre, i, "type", type));
  const ConfigValue& at = v.at(pre + ".at_s");
  check_normal_mass(v.doc(), at);
  check_support(v.doc(), at, "a time within the run [0, duration_s) = [0, " + fmt_g(duration) + ") s",
                [duration](double x) { return x >= 0.0 && x < duration; });
  c.parameters.push_back(fault_parameter(pre, i, "at_s", at));
  for (const Key* k : config::detail::children(campaign_schema(), "faults[]")) {
    const std::string key = config::schema::leaf_name(k->path);
    if (key == "surface" || key == "type" || key == "at_s") continue;
    std::string path = pre;
    path += "." + key;
    const Key& scenario_key = scenario_fault_key(key);
    if (!fault_key_given(v, path, scenario_key, types)) continue;
    const ConfigValue& dist = v.at(path);
    check_normal_mass(v.doc(), dist);
    check_key_bound(v.doc(), dist, scenario_key, scenario_key.path, false);
    check_fault_limits(v.doc(), key, dist, types, reach);
    c.parameters.push_back(fault_parameter(pre, i, key, dist));
  }
}

void check_envelope_period(const Values& v, Campaign& c) {
  const double duration = c.duration();
  if (!v.given("envelope_period_s")) {
    c.envelope_period_s = std::min(c.envelope_period_s, duration);
    return;
  }
  const double n = c.envelope_period_s / c.base.step_s;
  if (std::abs(n - std::round(n)) > 1e-6 || c.envelope_period_s > duration) {
    v.fail("envelope_period_s",
           "a whole number of steps of step_s (" + fmt_g(c.base.step_s) + " s), no longer than the run");
  }
}

void check_worst(const Values& v, const Campaign& c) {
  for (std::size_t i = 0; i < c.worst_metrics.size(); ++i) {
    const auto first = std::find(c.worst_metrics.begin(), c.worst_metrics.end(), c.worst_metrics[i]);
    if (first != c.worst_metrics.begin() + static_cast<std::ptrdiff_t>(i)) {
      v.doc().fail_msg("worst.metrics[" + std::to_string(i) + "]", "'" + c.worst_metrics[i] + "' is listed twice");
    }
  }
}

// What the runs depend on: the campaign and every file its scenarios are built from (in order).
std::vector<std::string> input_files(const std::string& path, const Campaign& c) {
  std::vector<std::string> files = {path, c.base_scenario_file, c.aircraft_file, c.actuator_file};
  for (const Variant& v : c.variants) {
    files.push_back(v.controller_file);
    files.push_back(v.allocator_file);
    if (v.fdir_file.empty()) continue;
    files.push_back(v.fdir_file);
    files.insert(files.end(), v.fdir_allocator_files.begin(), v.fdir_allocator_files.end());
  }
  return files;
}

std::uint64_t fingerprint(const std::vector<std::string>& files) {
  std::uint64_t h = fnv1a64(read_text(files.front()));
  for (std::size_t i = 1; i < files.size(); ++i) h = fnv1a64(read_text(files[i]), fnv1a64(std::string(1, '\0'), h));
  return h;
}

}  // namespace

bool fault_key_applies(const std::string& key, FaultType type) {
  const std::vector<std::string> users = users_of(scenario_fault_key(key));
  return users.empty() || std::find(users.begin(), users.end(), fault_type_name(type)) != users.end();
}

Campaign load_campaign(const std::string& path) {
  const Doc d(path);
  const Values v = config::detail::validate(d, campaign_schema());
  Campaign c = config::detail::read_as<Campaign>(v);
  c.source_file = path;
  if (!is_file_name(c.name)) v.fail("name", "a name of letters, digits, '-' and '_' (it names files)");
  const fs::path root = fs::absolute(fs::path(path)).parent_path().parent_path();
  check_base_scenario(v, root, c);
  check_duration(v, c);
  complete_variants(v, root, c);
  const Parsed parsed = read_dispersions(v, c);
  check_overlaps(d, parsed);
  const std::array<InnerLimits, kSurfaces> inner = inner_limits(d, parsed, c.base);
  for (const auto& entry : parsed) c.parameters.push_back(entry.first);
  if (v.has("faults")) {
    c.fault_count = static_cast<int>(v.count("faults"));
    for (std::size_t i = 0; i < v.count("faults"); ++i) read_fault(v, i, inner, c);
  }
  check_envelope_period(v, c);
  check_worst(v, c);
  if (!(c.statistics.confidence < 1.0)) v.fail("statistics.confidence", "a fraction in (0, 1)");
  c.inputs = input_files(path, c);
  c.fingerprint = fingerprint(c.inputs);
  return c;
}

const char* campaign_kind_name(CampaignKind k) { return k == CampaignKind::kFdir ? "fdir" : "control"; }

std::int64_t Campaign::steps() const { return static_cast<std::int64_t>(std::llround(duration() / base.step_s)); }
std::int64_t Campaign::envelope_stride_steps() const {
  return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::llround(envelope_period_s / base.step_s)));
}
std::int64_t Campaign::envelope_samples() const {
  const std::int64_t stride = envelope_stride_steps();
  return (steps() + stride - 1) / stride;
}

const std::vector<MetricField>& metric_fields() {
  static const std::vector<MetricField> fields = [] {
    std::vector<MetricField> f;
    f.push_back({"steps", MetricKind::kCount});
    for (const char* g : {"rms", "max_abs"}) {
      for (const char* a : {"alpha_deg", "beta_deg", "p_deg_s"})
        f.push_back({std::string(g) + "." + a, MetricKind::kReal});
    }
    for (const char* g : {"total_variation_deg", "saturation_fraction"}) {
      for (auto s : kSurfaceNames) f.push_back({std::string(g) + "." + std::string(s), MetricKind::kReal});
    }
    f.push_back({"allocation_error_rms", MetricKind::kReal});
    f.push_back({"deadline_misses", MetricKind::kCount});
    f.push_back({"bounded", MetricKind::kFlag});
    return f;
  }();
  return fields;
}

double metric_value(const RunMetrics& m, std::size_t field) {
  switch (field) {
    case 0:
      return static_cast<double>(m.steps);
    case 1:
      return m.rms_alpha_deg;
    case 2:
      return m.rms_beta_deg;
    case 3:
      return m.rms_p_deg_s;
    case 4:
      return m.max_abs_alpha_deg;
    case 5:
      return m.max_abs_beta_deg;
    case 6:
      return m.max_abs_p_deg_s;
    default:
      break;
  }
  constexpr auto surfaces = static_cast<std::size_t>(kSurfaces);
  if (field >= 7 && field < 7 + surfaces) return m.total_variation_deg[field - 7];
  if (field >= 7 + surfaces && field < 7 + 2 * surfaces) return m.saturation_fraction[field - 7 - surfaces];
  switch (field - 7 - 2 * surfaces) {
    case 0:
      return m.allocation_error_rms;
    case 1:
      return static_cast<double>(m.deadline_misses);
    case 2:
      return m.bounded ? 1.0 : 0.0;
    default:
      break;
  }
  return std::nan("");
}

int metric_index(const std::string& name) {
  const auto& f = metric_fields();
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace fcs::campaign
