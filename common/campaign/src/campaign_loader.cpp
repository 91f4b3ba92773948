// Campaign files (config/campaigns/*.yaml), read with the scenario loader's YAML wrapper so that a bad
// campaign gets the same "file: key 'path': expected ..., got ..." messages as a bad scenario.
#include "fcs/campaign/campaign.hpp"

#include "fcs/campaign/random.hpp"
#include "fcs/config/loader.hpp"
#include "yaml_doc.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <sstream>

namespace fcs::campaign {

namespace {

namespace fs = std::filesystem;
using config::ConfigError;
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

std::string list_names(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// <config root>/<kind>/<name>.yaml, by the scenario loader's rule; an unknown name lists the known ones.
std::string preset_file(const Doc& d, const YAML::Node& map, const std::string& prefix, const std::string& key,
                        const fs::path& root, const std::string& kind) {
  const std::string full = Doc::join(prefix, key);
  const std::string name = d.string(map, prefix, key);
  if (name.find('/') != std::string::npos || name.find("..") != std::string::npos) {
    d.fail(full, "a preset name (no path separators)", map[key]);
  }
  const fs::path dir = root / kind;
  const fs::path file = dir / (name + ".yaml");
  std::error_code ec;
  if (fs::exists(file, ec)) return file.string();
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  d.fail_msg(full, "unknown " + kind + " preset '" + name + "' (no file " + file.string() +
                       "; known: " + (names.empty() ? std::string("none") : list_names(names)) + ")");
}

// ---- distributions

// Where each value of a distribution's support was written: the node and its key path.
struct SupportPoint {
  double value;
  std::string key;
  YAML::Node node;
};

struct ParsedDistribution {
  Distribution dist;
  std::vector<SupportPoint> support;  // numbers: the bounds (uniform, normal), every value (choice), the value (fixed)
};

const char* const kDistributionExpected = "a number or a mapping {distribution: uniform | normal | choice, ...}";

// names: the allowed names for a distribution of names (nullptr: numbers).
ParsedDistribution parse_distribution(const Doc& d, const YAML::Node& n, const std::string& key,
                                      const std::vector<std::string>* names) {
  ParsedDistribution p;
  Distribution& dist = p.dist;
  dist.of_names = names != nullptr;
  auto check_name = [&](const YAML::Node& v, const std::string& k) {
    const std::string expected = "one of " + list_names(*names);
    if (!v.IsScalar() || std::find(names->begin(), names->end(), v.Scalar()) == names->end()) d.fail(k, expected, v);
    return v.Scalar();
  };
  if (n.IsScalar()) {
    dist.kind = DistributionKind::kFixed;
    if (names) {
      dist.names.push_back(check_name(n, key));
      dist.weights.push_back(1.0);
    } else {
      dist.min = dist.max = d.to_number(n, key);
      p.support.push_back({dist.min, key, n});
    }
    return p;
  }
  if (!n.IsMap()) {
    d.fail(key, names ? "a name or a mapping {distribution: choice, values: [...]}" : kDistributionExpected, n);
  }
  const std::string kind = names ? d.one_of(n, key, "distribution", {"choice"})
                                 : d.one_of(n, key, "distribution", {"uniform", "normal", "choice"});
  if (kind == "uniform" || kind == "normal") {
    if (kind == "uniform") {
      d.only_keys(n, key, {"distribution", "min", "max"});
      dist.kind = DistributionKind::kUniform;
    } else {
      d.only_keys(n, key, {"distribution", "mean", "sigma", "min", "max"});
      dist.kind = DistributionKind::kNormal;
      dist.mean = d.number(n, key, "mean");
      dist.sigma = d.positive(n, key, "sigma");
    }
    dist.min = d.number(n, key, "min");
    dist.max = d.number(n, key, "max");
    if (!(dist.max > dist.min))
      d.fail(Doc::join(key, "max"), "a number greater than min (" + n["min"].Scalar() + ")", n["max"]);
    if (kind == "normal") {
      const double mass = normal_mass(dist.mean, dist.sigma, dist.min, dist.max);
      if (!(mass >= kMinNormalMass)) {
        d.fail_msg(key, "expected bounds [min, max] that hold at least 1 % of the normal distribution (they hold " +
                            fmt_g(100.0 * mass, 3) + " %)");
      }
    }
    p.support.push_back({dist.min, Doc::join(key, "min"), n["min"]});
    p.support.push_back({dist.max, Doc::join(key, "max"), n["max"]});
    return p;
  }
  d.only_keys(n, key, {"distribution", "values", "weights"});
  dist.kind = DistributionKind::kChoice;
  const YAML::Node values = d.child(n, key, "values");
  const std::string values_key = Doc::join(key, "values");
  if (!values.IsSequence() || values.size() == 0)
    d.fail(values_key, names ? "a non-empty list of names" : "a non-empty list of numbers", values);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const std::string k = values_key + "[" + std::to_string(i) + "]";
    if (names) {
      dist.names.push_back(check_name(values[i], k));
    } else {
      dist.values.push_back(d.to_number(values[i], k));
      p.support.push_back({dist.values.back(), k, values[i]});
    }
  }
  const std::size_t count = values.size();
  if (n["weights"].IsDefined()) {
    const YAML::Node w = n["weights"];
    const std::string wk = Doc::join(key, "weights");
    if (!w.IsSequence() || w.size() != count)
      d.fail(wk, "a list of " + std::to_string(count) + " weights (one per value)", w);
    for (std::size_t i = 0; i < count; ++i) {
      const std::string k = wk + "[" + std::to_string(i) + "]";
      const double v = d.to_number(w[i], k);
      if (!(v > 0.0)) d.fail(k, "a weight > 0", w[i]);
      dist.weights.push_back(v);
    }
  } else {
    dist.weights.assign(count, 1.0);
  }
  return p;
}

// Every point of the support must satisfy ok; the message states the parameter's physical range.
void check_support(const Doc& d, const ParsedDistribution& p, const std::string& expected,
                   const std::function<bool(double)>& ok) {
  for (const SupportPoint& s : p.support) {
    if (!ok(s.value)) d.fail(s.key, expected, s.node);
  }
}

double support_min(const ParsedDistribution& p) {
  double v = p.support.front().value;
  for (const auto& s : p.support) v = std::min(v, s.value);
  return v;
}
double support_max(const ParsedDistribution& p) {
  double v = p.support.front().value;
  for (const auto& s : p.support) v = std::max(v, s.value);
  return v;
}

// ---- parameter names

struct Range {
  std::string expected;
  std::function<bool(double)> ok;
};

Range any_number() {
  return {"a finite number", [](double) { return true; }};
}
Range positive(const std::string& what) {
  return {"a number > 0 (" + what + ")", [](double v) { return v > 0.0; }};
}

// The parameter a name stands for; a '*' in a row or surface position stands for every row or surface.
struct NamePattern {
  Target target;
  int row = -1;  // -1: '*'
  int col = -1;
  bool has_row = false;
  bool has_col = false;
  std::string suffix_template;  // rebuilds the concrete name: "{row}" and "{col}" replaced
};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = s.find(sep, start);
    parts.push_back(s.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return parts;
    start = at + 1;
  }
}

const char* const kKnownParameters =
    "aircraft.Z_gamma_si.<row>.<surface>, aircraft.Z_gamma_scale.<row>.<surface>, aircraft.Z_gamma_scale.<row>, "
    "aircraft.uncertainty_f_delta.gain, aircraft.uncertainty_f_delta.yaw_factor, aircraft.disturbance_d.gain_rad, "
    "aircraft.disturbance_d.weights.<surface>, aircraft.surfaces.<surface>.rate_limit_deg_s | position_min_deg | "
    "position_max_deg, actuator.slope | dead_zone_width_rad | dead_zone_right_rad | dead_zone_left_rad | "
    "backlash_gap_rad | backlash_right_rad | backlash_left_rad, initial_state.alpha_deg | beta_deg | p_deg_s | "
    "q_deg_s | r_deg_s, reference[<i>].value_deg | value_deg_s; <row> is alpha, beta, p, q, r or *, <surface> a "
    "surface name or *";

template <class Names>
int index_in(const std::string& s, const Names& names) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == s) return static_cast<int>(i);
  }
  return -1;
}

std::optional<NamePattern> parse_name(const std::string& name) {
  const std::vector<std::string> p = split(name, '.');
  auto row_of = [](const std::string& s) { return s == "*" ? -1 : index_in(s, kStateNames); };
  auto col_of = [](const std::string& s) { return s == "*" ? -1 : index_in(s, kSurfaceNames); };
  auto valid_row = [&](const std::string& s) { return s == "*" || index_in(s, kStateNames) >= 0; };
  auto valid_col = [&](const std::string& s) { return s == "*" || index_in(s, kSurfaceNames) >= 0; };
  NamePattern n{};
  if (p.size() == 4 && p[0] == "aircraft" && (p[1] == "Z_gamma_si" || p[1] == "Z_gamma_scale") && valid_row(p[2]) &&
      valid_col(p[3])) {
    n.target = p[1] == "Z_gamma_si" ? Target::kZGammaEntry : Target::kZGammaEntryScale;
    n.has_row = n.has_col = true;
    n.row = row_of(p[2]);
    n.col = col_of(p[3]);
    n.suffix_template = "aircraft." + p[1] + ".{row}.{col}";
    return n;
  }
  if (p.size() == 3 && p[0] == "aircraft" && p[1] == "Z_gamma_scale" && valid_row(p[2])) {
    n.target = Target::kZGammaRowScale;
    n.has_row = true;
    n.row = row_of(p[2]);
    n.suffix_template = "aircraft.Z_gamma_scale.{row}";
    return n;
  }
  if (p.size() == 3 && p[0] == "aircraft" && p[1] == "uncertainty_f_delta" &&
      (p[2] == "gain" || p[2] == "yaw_factor")) {
    n.target = p[2] == "gain" ? Target::kFDeltaGain : Target::kFDeltaYawFactor;
    n.suffix_template = name;
    return n;
  }
  if (p.size() == 3 && p[0] == "aircraft" && p[1] == "disturbance_d" && p[2] == "gain_rad") {
    n.target = Target::kDisturbanceGain;
    n.suffix_template = name;
    return n;
  }
  if (p.size() == 4 && p[0] == "aircraft" && p[1] == "disturbance_d" && p[2] == "weights" && valid_col(p[3])) {
    n.target = Target::kDisturbanceWeight;
    n.has_col = true;
    n.col = col_of(p[3]);
    n.suffix_template = "aircraft.disturbance_d.weights.{col}";
    return n;
  }
  if (p.size() == 4 && p[0] == "aircraft" && p[1] == "surfaces" && valid_col(p[2]) &&
      (p[3] == "rate_limit_deg_s" || p[3] == "position_min_deg" || p[3] == "position_max_deg")) {
    n.target = p[3] == "rate_limit_deg_s"   ? Target::kRateLimit
               : p[3] == "position_min_deg" ? Target::kPositionMin
                                            : Target::kPositionMax;
    n.has_col = true;
    n.col = col_of(p[2]);
    n.suffix_template = "aircraft.surfaces.{col}." + p[3];
    return n;
  }
  if (p.size() == 2 && p[0] == "actuator") {
    static const std::pair<const char*, Target> kActuator[] = {{"slope", Target::kSlope},
                                                               {"dead_zone_width_rad", Target::kDeadZoneWidth},
                                                               {"dead_zone_right_rad", Target::kDeadZoneRight},
                                                               {"dead_zone_left_rad", Target::kDeadZoneLeft},
                                                               {"backlash_gap_rad", Target::kBacklashGap},
                                                               {"backlash_right_rad", Target::kBacklashRight},
                                                               {"backlash_left_rad", Target::kBacklashLeft}};
    for (const auto& [key, target] : kActuator) {
      if (p[1] == key) {
        n.target = target;
        n.suffix_template = name;
        return n;
      }
    }
    return std::nullopt;
  }
  if (p.size() == 2 && p[0] == "initial_state") {
    static const char* const kKeys[kStates] = {"alpha_deg", "beta_deg", "p_deg_s", "q_deg_s", "r_deg_s"};
    for (int i = 0; i < kStates; ++i) {
      if (p[1] == kKeys[i]) {
        n.target = Target::kInitialState;
        n.row = i;
        n.suffix_template = name;
        return n;
      }
    }
    return std::nullopt;
  }
  if (p.size() == 2 && p[0].rfind("reference[", 0) == 0 && p[0].back() == ']' &&
      (p[1] == "value_deg" || p[1] == "value_deg_s")) {
    const std::string digits = p[0].substr(10, p[0].size() - 11);
    if (digits.empty() || digits.size() > 6 || !std::all_of(digits.begin(), digits.end(), ::isdigit))
      return std::nullopt;
    n.target = Target::kReferenceValue;
    n.row = std::stoi(digits);
    n.suffix_template = name;
    return n;
  }
  return std::nullopt;
}

std::string concrete_name(const NamePattern& n, int row, int col) {
  std::string s = n.suffix_template;
  auto put = [&s](const std::string& tag, std::string_view value) {
    const auto at = s.find(tag);
    if (at != std::string::npos) s.replace(at, tag.size(), std::string(value));
  };
  if (n.has_row) put("{row}", kStateNames[static_cast<std::size_t>(row)]);
  if (n.has_col) put("{col}", kSurfaceNames[static_cast<std::size_t>(col)]);
  return s;
}

// The physical range of a (non-fault) target; what the config loaders would refuse is refused here.
Range range_of(Target t) {
  switch (t) {
    case Target::kZGammaEntryScale:
    case Target::kZGammaRowScale:
      return positive("a factor on the nominal effectiveness; a scale cannot change its sign");
    case Target::kDisturbanceGain:
      return {"a number >= 0 (the disturbance amplitude d, eq. 49)", [](double v) { return v >= 0.0; }};
    case Target::kRateLimit:
      return positive("a rate limit in deg/s");
    case Target::kSlope:
      return positive("the actuator slope phi, eq. 6");
    case Target::kDeadZoneWidth:
    case Target::kDeadZoneRight:
    case Target::kDeadZoneLeft:
      return positive("a dead-zone width in rad, z_r and z_l of eq. 7");
    case Target::kBacklashGap:
    case Target::kBacklashRight:
      return positive("a backlash gap in rad, Z_r of eq. 10");
    case Target::kBacklashLeft:
      return {"a number < 0 (the backlash gap Z_l < 0 of eq. 10, in rad)", [](double v) { return v < 0.0; }};
    default:
      return any_number();
  }
}

// The scalar values of the scenario a parameter sets, by name, to refuse two parameters setting one.
std::vector<std::string> touched(const Parameter& p) {
  auto z = [](int row, int col) {
    return "Z_gamma[" + std::string(kStateNames[static_cast<std::size_t>(row)]) + "][" +
           std::string(kSurfaceNames[static_cast<std::size_t>(col)]) + "]";
  };
  switch (p.target) {
    case Target::kZGammaEntry:
    case Target::kZGammaEntryScale:
      return {z(p.row, p.col)};
    case Target::kZGammaRowScale: {
      std::vector<std::string> out;
      out.reserve(kSurfaces);
      for (int c = 0; c < kSurfaces; ++c) out.push_back(z(p.row, c));
      return out;
    }
    case Target::kDeadZoneWidth:
      return {"dead_zone_right_rad", "dead_zone_left_rad"};
    case Target::kDeadZoneRight:
      return {"dead_zone_right_rad"};
    case Target::kDeadZoneLeft:
      return {"dead_zone_left_rad"};
    case Target::kBacklashGap:
      return {"backlash_right_rad", "backlash_left_rad"};
    case Target::kBacklashRight:
      return {"backlash_right_rad"};
    case Target::kBacklashLeft:
      return {"backlash_left_rad"};
    case Target::kFault:
      return {};
    default:
      return {p.name};
  }
}

// ---- faults

struct FaultKey {
  const char* key;
  FaultField field;
};
constexpr FaultKey kFaultKeys[] = {
    {"surface", FaultField::kSurface},
    {"type", FaultField::kType},
    {"at_s", FaultField::kAtS},
    {"duration_s", FaultField::kDurationS},
    {"angle_deg", FaultField::kAngleDeg},
    {"direction", FaultField::kDirection},
    {"factor", FaultField::kFactor},
    {"bias_deg", FaultField::kBiasDeg},
    {"growth_deg", FaultField::kGrowthDeg},
    {"amplitude_deg", FaultField::kAmplitudeDeg},
    {"frequency_hz", FaultField::kFrequencyHz},
    {"mode", FaultField::kMode},
};

// The fault types that read a field (empty: every type).
std::vector<FaultType> users_of(FaultField f) {
  switch (f) {
    case FaultField::kAngleDeg:
      return {FaultType::kStuck};
    case FaultField::kDirection:
      return {FaultType::kHardover};
    case FaultField::kFactor:
      return {FaultType::kLossOfEffectiveness, FaultType::kRateDegradation};
    case FaultField::kBiasDeg:
      return {FaultType::kBias};
    case FaultField::kGrowthDeg:
      return {FaultType::kDeadzoneGrowth, FaultType::kBacklashGrowth};
    case FaultField::kAmplitudeDeg:
    case FaultField::kFrequencyHz:
    case FaultField::kMode:
      return {FaultType::kOscillation};
    default:
      return {};
  }
}

// The fields a fault type needs (the scenario loader's required keys).
std::vector<FaultField> required_by(FaultType t) {
  switch (t) {
    case FaultType::kLossOfEffectiveness:
    case FaultType::kRateDegradation:
      return {FaultField::kFactor};
    case FaultType::kBias:
      return {FaultField::kBiasDeg};
    case FaultType::kDeadzoneGrowth:
    case FaultType::kBacklashGrowth:
      return {FaultField::kGrowthDeg};
    case FaultType::kOscillation:
      return {FaultField::kAmplitudeDeg, FaultField::kFrequencyHz, FaultField::kMode};
    default:
      return {};
  }
}

const char* fault_key_name(FaultField f) {
  for (const auto& k : kFaultKeys) {
    if (k.field == f) return k.key;
  }
  return "?";
}

std::vector<std::string> fault_type_names() {
  std::vector<std::string> out;
  for (FaultType t :
       {FaultType::kStuck, FaultType::kHardover, FaultType::kFloat, FaultType::kLossOfEffectiveness, FaultType::kBias,
        FaultType::kRateDegradation, FaultType::kDeadzoneGrowth, FaultType::kBacklashGrowth, FaultType::kOscillation}) {
    out.push_back(fault_type_name(t));
  }
  return out;
}

template <class Views>
std::vector<std::string> to_strings(const Views& views) {
  return std::vector<std::string>(views.begin(), views.end());
}

// The position range every run of the campaign keeps for a surface: the nominal limits narrowed by
// dispersed ones (the largest lower limit, the smallest upper limit any run can draw).
struct InnerLimits {
  double lo_rad, hi_rad;
};

}  // namespace

bool fault_field_applies(FaultField field, FaultType type) {
  const std::vector<FaultType> users = users_of(field);
  return users.empty() || std::find(users.begin(), users.end(), type) != users.end();
}

const char* fault_field_key(FaultField field) { return fault_key_name(field); }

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

namespace {

// A campaign or variant name: letters, digits, '-' and '_' (it names files, columns and directories).
bool is_file_name(const std::string& name) {
  return std::all_of(name.begin(), name.end(),
                     [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_'; });
}

void read_name(const Doc& d, const YAML::Node& r, Campaign& c) {
  c.name = d.string(r, "", "name");
  if (!is_file_name(c.name)) d.fail("name", "a name of letters, digits, '-' and '_' (it names files)", r["name"]);
  if (r["description"].IsDefined()) c.description = d.string(r, "", "description");
}

// The base scenario, the aircraft and actuator files it reads, and <config root>/services.yaml.
void read_base_scenario(const Doc& d, const YAML::Node& r, const fs::path& root, Campaign& c) {
  c.base_scenario_name = d.string(r, "", "base_scenario");
  c.base_scenario_file = preset_file(d, r, "", "base_scenario", root, "scenarios");
  c.base = config::load_scenario(c.base_scenario_file);
  {
    const YAML::Node s = YAML::LoadFile(c.base_scenario_file);  // loaded above: its keys are all there
    c.aircraft_file = (root / "aircraft" / (s["aircraft"].Scalar() + ".yaml")).string();
    c.actuator_file = (root / "actuators" / (s["actuator"].Scalar() + ".yaml")).string();
  }
  for (std::size_t i = 0; i < c.base.faults.size(); ++i) {
    if (c.base.faults[i].spec.id.rfind("campaign-fault-", 0) == 0) {
      d.fail_msg("base_scenario", "its faults[" + std::to_string(i) + "] has the id '" + c.base.faults[i].spec.id +
                                      "', which the campaign's drawn faults use (campaign-fault-<k>)");
    }
  }
  if (fs::exists(root / "services.yaml")) c.services_file = (root / "services.yaml").string();
}

// duration_s, when given: a whole number of the base scenario's steps.
void read_duration(const Doc& d, const YAML::Node& r, Campaign& c) {
  if (!r["duration_s"].IsDefined()) return;
  const double dur = d.positive(r, "", "duration_s");
  const double n = dur / c.base.step_s;
  if (!(n <= 1e9)) d.fail("duration_s", "at most 1e9 steps of the base scenario's step_s", r["duration_s"]);
  if (std::abs(n - std::round(n)) > 1e-6 || n < 1.0) {
    d.fail("duration_s", "a whole number of steps of the base scenario's step_s (" + fmt_g(c.base.step_s) + " s)",
           r["duration_s"]);
  }
  c.duration_s = dur;
}

// variants[i]: its presets named or the base scenario's (base_doc), loaded; a name not already taken.
Variant read_variant(const Doc& d, const YAML::Node& e, const std::string& pre, const fs::path& root,
                     const YAML::Node& base_doc, const Campaign& c) {
  if (!e.IsMap()) d.fail(pre, "a mapping {name, controller, allocator, reconfiguration}", e);
  d.only_keys(e, pre, {"name", "controller", "allocator", "reconfiguration"});
  Variant v;
  v.name = d.string(e, pre, "name");
  if (!is_file_name(v.name)) {
    d.fail(pre + ".name", "a name of letters, digits, '-' and '_' (it names columns and directories)", e["name"]);
  }
  for (std::size_t j = 0; j < c.variants.size(); ++j) {
    if (c.variants[j].name == v.name)
      d.fail_msg(pre + ".name", "'" + v.name + "' is already the name of variants[" + std::to_string(j) + "]");
  }
  if (e["controller"].IsDefined()) {
    v.controller = d.string(e, pre, "controller");
    v.controller_file = preset_file(d, e, pre, "controller", root, "controllers");
  } else {
    v.controller = base_doc["controller"].Scalar();
    v.controller_file = (root / "controllers" / (v.controller + ".yaml")).string();
  }
  if (e["allocator"].IsDefined()) {
    v.allocator = d.string(e, pre, "allocator");
    v.allocator_file = preset_file(d, e, pre, "allocator", root, "allocators");
  } else {
    v.allocator = base_doc["allocator"].Scalar();
    v.allocator_file = (root / "allocators" / (v.allocator + ".yaml")).string();
  }
  v.reconfiguration = c.base.allocator.reconfiguration;
  if (e["reconfiguration"].IsDefined()) {
    v.reconfiguration = *reconfiguration_from_name(d.one_of(e, pre, "reconfiguration", {"none", "truth", "detected"}));
    if (v.reconfiguration == Reconfiguration::kDetected && c.base.fdir.mode != FdirMode::kActive)
      d.fail(pre + ".reconfiguration", "none or truth, or a base scenario with an fdir preset in active mode",
             e["reconfiguration"]);
  }
  v.controller_config = config::load_controller(v.controller_file);
  v.controller_config.name = v.controller;
  v.allocator_config = config::load_allocator(v.allocator_file);
  v.allocator_config.name = v.allocator;
  v.allocator_config.reconfiguration = v.reconfiguration;
  return v;
}

void read_variants(const Doc& d, const YAML::Node& r, const fs::path& root, Campaign& c) {
  const YAML::Node list = d.child(r, "", "variants");
  if (!list.IsSequence() || list.size() == 0)
    d.fail("variants", "a non-empty list of {name, controller, allocator, reconfiguration}", list);
  const YAML::Node base_doc = YAML::LoadFile(c.base_scenario_file);
  for (std::size_t i = 0; i < list.size(); ++i) {
    c.variants.push_back(read_variant(d, list[i], "variants[" + std::to_string(i) + "]", root, base_doc, c));
  }
}

using ParsedParameters = std::vector<std::pair<Parameter, ParsedDistribution>>;

// One entry of dispersions: the parameter it names, one per row and surface a '*' stands for.
void read_dispersion(const Doc& d, const std::string& name, const YAML::Node& value, ParsedParameters& parsed) {
  const std::string key = "dispersions." + name;
  const auto pattern = parse_name(name);
  if (!pattern) d.fail_msg(key, std::string("not a parameter that can be dispersed (known: ") + kKnownParameters + ")");
  const ParsedDistribution dist = parse_distribution(d, value, key, nullptr);
  check_support(d, dist, range_of(pattern->target).expected, range_of(pattern->target).ok);
  const int row_lo = pattern->row < 0 ? 0 : pattern->row, row_hi = pattern->row < 0 ? kStates - 1 : pattern->row;
  const int col_lo = pattern->col < 0 ? 0 : pattern->col, col_hi = pattern->col < 0 ? kSurfaces - 1 : pattern->col;
  for (int row = row_lo; row <= (pattern->has_row ? row_hi : row_lo); ++row) {
    for (int col = col_lo; col <= (pattern->has_col ? col_hi : col_lo); ++col) {
      Parameter p;
      p.name = concrete_name(*pattern, row, col);
      p.key = key;
      p.target = pattern->target;
      p.row = pattern->has_row || pattern->target == Target::kInitialState || pattern->target == Target::kReferenceValue
                  ? row
                  : 0;
      p.col = pattern->has_col ? col : 0;
      p.distribution = dist.dist;
      parsed.emplace_back(std::move(p), dist);
    }
  }
}

// Dispersions of the model, the actuators, the initial state and the reference, in the file's order.
ParsedParameters read_dispersions(const Doc& d, const YAML::Node& r) {
  ParsedParameters parsed;
  if (!r["dispersions"].IsDefined()) return parsed;
  const YAML::Node disp = r["dispersions"];
  if (!disp.IsMap()) d.fail("dispersions", "a mapping of parameter names to distributions (or {})", disp);
  for (const auto& kv : disp) read_dispersion(d, d.key_name(kv.first, "dispersions"), kv.second, parsed);
  return parsed;
}

// A dead-zone or backlash parameter needs an actuator preset of that kind.
void check_actuator_kind(const Doc& d, const Parameter& p, const Scenario& b) {
  const bool dz =
      p.target == Target::kDeadZoneWidth || p.target == Target::kDeadZoneRight || p.target == Target::kDeadZoneLeft;
  const bool bl =
      p.target == Target::kBacklashGap || p.target == Target::kBacklashRight || p.target == Target::kBacklashLeft;
  if ((dz && b.actuator.kind != NonlinearityKind::kDeadZone) ||
      (bl && b.actuator.kind != NonlinearityKind::kBacklash)) {
    d.fail_msg(p.key, "the base scenario's actuator preset '" + b.actuator_preset_name + "' has no " +
                          (dz ? "dead zone" : "backlash") + " to disperse");
  }
}

// reference[i].value_deg | value_deg_s: step i exists, and the unit is its axis's.
void check_reference_step(const Doc& d, const Parameter& p, const Scenario& b) {
  const auto& steps = b.reference.steps();
  if (p.row >= static_cast<int>(steps.size())) {
    d.fail_msg(p.key, "the base scenario has " + std::to_string(steps.size()) +
                          " reference steps (reference[0] to reference[" +
                          std::to_string(static_cast<int>(steps.size()) - 1) + "])");
  }
  const bool rate = steps[static_cast<std::size_t>(p.row)].axis == 2;
  if (rate != (p.name.size() > 6 && p.name.compare(p.name.size() - 6, 6, "_deg_s") == 0)) {
    d.fail_msg(p.key,
               std::string("reference[") + std::to_string(p.row) + "] is a " +
                   std::string(kReferenceNames[static_cast<std::size_t>(steps[static_cast<std::size_t>(p.row)].axis)]) +
                   " step: its value is " + (rate ? "value_deg_s" : "value_deg"));
  }
}

// Cross-checks against the base scenario and between parameters: no value set by two of them.
void check_dispersions(const Doc& d, const ParsedParameters& parsed, const Scenario& b) {
  std::map<std::string, std::string> owners;  // touched value -> parameter key
  for (const auto& entry : parsed) {
    const Parameter& p = entry.first;
    for (const std::string& t : touched(p)) {
      const auto [owner, fresh] = owners.emplace(t, p.key);
      if (!fresh) d.fail_msg(p.key, "sets " + t + ", which '" + owner->second + "' already sets");
    }
    check_actuator_kind(d, p, b);
    if (p.target == Target::kReferenceValue) check_reference_step(d, p, b);
  }
}

// The position range every run keeps for each surface; it must hold the failsafe position.
std::array<InnerLimits, kSurfaces> inner_limits(const Doc& d, const ParsedParameters& parsed, const Scenario& b) {
  std::array<InnerLimits, kSurfaces> inner{};
  for (int s = 0; s < kSurfaces; ++s) {
    const auto si = static_cast<std::size_t>(s);
    inner[si] = {b.aircraft.limits[si].position_min_rad, b.aircraft.limits[si].position_max_rad};
    std::string lo_key, hi_key;
    for (const auto& [p, dist] : parsed) {
      if (p.col != s) continue;
      if (p.target == Target::kPositionMin) {
        inner[si].lo_rad = support_max(dist) * kRadPerDeg;
        lo_key = p.key;
      } else if (p.target == Target::kPositionMax) {
        inner[si].hi_rad = support_min(dist) * kRadPerDeg;
        hi_key = p.key;
      }
    }
    const std::string surface(kSurfaceNames[si]);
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

// What a fault dispersion is checked against: the names it may draw, the run and the surfaces' limits.
struct FaultRules {
  std::vector<std::string> surface_names = to_strings(kSurfaceNames);
  std::vector<std::string> type_names = fault_type_names();
  std::vector<std::string> directions = {"latched", "upper", "lower"};
  std::vector<std::string> modes = {"liquid", "solid"};
  std::array<InnerLimits, kSurfaces> inner{};
  double duration = 0.0;
};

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

Parameter fault_parameter(const std::string& pre, std::size_t i, FaultField f, const ParsedDistribution& dist) {
  Parameter p;
  p.name = pre + "." + fault_key_name(f);
  p.key = p.name;
  p.target = Target::kFault;
  p.row = static_cast<int>(i);
  p.fault_field = f;
  p.distribution = dist.dist;
  return p;
}

// Whether the optional field `key` of a fault is given: missing is refused when a drawn type needs
// it, given when no drawn type reads it.
bool fault_field_given(const Doc& d, const YAML::Node& e, const std::string& key, const FaultKey& fk,
                       const std::vector<FaultType>& types, const std::vector<std::string>& type_names) {
  const std::vector<FaultType> users = users_of(fk.field);
  bool used = users.empty();
  for (FaultType t : types) used = used || std::find(users.begin(), users.end(), t) != users.end();
  if (!e[fk.key].IsDefined()) {
    for (FaultType t : types) {
      const auto req = required_by(t);
      if (std::find(req.begin(), req.end(), fk.field) != req.end()) {
        throw ConfigError(d.path() + ": key '" + key + "' is missing (a " + fault_type_name(t) + " fault needs it)");
      }
    }
    return false;
  }
  if (!used) {
    throw ConfigError(d.path() + ": key '" + key + "' is not used by any of the fault types drawn (" +
                      list_names(type_names) + ")");
  }
  return true;
}

// The physical range of an optional fault field, for the candidate surfaces and the drawn types.
void check_fault_field(const Doc& d, FaultField field, const ParsedDistribution& dist,
                       const std::vector<FaultType>& types, const CandidateReach& reach) {
  const double lo = reach.lo, hi = reach.hi;
  const double travel_deg = reach.travel * kDegPerRad;
  switch (field) {
    case FaultField::kDurationS:
      check_support(d, dist, "a duration >= 0 s (0: until the end of the run)", [](double v) { return v >= 0.0; });
      break;
    case FaultField::kAngleDeg:
      check_support(d, dist,
                    "an angle within every candidate surface's limits [" + fmt_g(lo * kDegPerRad) + ", " +
                        fmt_g(hi * kDegPerRad) + "] deg",
                    [lo, hi](double v) { return v * kRadPerDeg >= lo && v * kRadPerDeg <= hi; });
      break;
    case FaultField::kFactor: {
      const bool rate = std::find(types.begin(), types.end(), FaultType::kRateDegradation) != types.end();
      if (rate) {
        check_support(d, dist, "a factor in (0, 1] (rate_degradation)", [](double v) { return v > 0.0 && v <= 1.0; });
      } else {
        check_support(d, dist, "a factor in [0, 1] (loss_of_effectiveness)",
                      [](double v) { return v >= 0.0 && v <= 1.0; });
      }
      break;
    }
    case FaultField::kBiasDeg:
      check_support(d, dist, "a bias no larger than every candidate surface's travel (" + fmt_g(travel_deg) + " deg)",
                    [travel_deg](double v) { return std::abs(v) <= travel_deg; });
      break;
    case FaultField::kGrowthDeg:
    case FaultField::kAmplitudeDeg:
      check_support(d, dist, "a width in [0, " + fmt_g(travel_deg) + "] deg (every candidate surface's travel)",
                    [travel_deg](double v) { return v >= 0.0 && v <= travel_deg; });
      break;
    case FaultField::kFrequencyHz:
      check_support(d, dist, "a frequency > 0 Hz", [](double v) { return v > 0.0; });
      break;
    default:
      break;
  }
}

// faults[i]: one parameter per field given, appended to c.parameters (surface, type and at_s first).
void read_fault(const Doc& d, const YAML::Node& e, std::size_t i, const FaultRules& rules, Campaign& c) {
  const std::string pre = "faults[" + std::to_string(i) + "]";
  if (!e.IsMap()) d.fail(pre, "a mapping {surface, type, at_s, ...}", e);
  d.only_keys(e, pre,
              {"surface", "type", "at_s", "duration_s", "angle_deg", "direction", "factor", "bias_deg", "growth_deg",
               "amplitude_deg", "frequency_hz", "mode"});
  const ParsedDistribution surface =
      parse_distribution(d, d.child(e, pre, "surface"), pre + ".surface", &rules.surface_names);
  const ParsedDistribution type = parse_distribution(d, d.child(e, pre, "type"), pre + ".type", &rules.type_names);
  std::vector<FaultType> types;
  types.reserve(type.dist.names.size());
  for (const auto& n : type.dist.names) types.push_back(*fault_type_from_name(n));
  const CandidateReach reach = candidate_reach(surface.dist.names, rules.inner);
  c.parameters.push_back(fault_parameter(pre, i, FaultField::kSurface, surface));
  c.parameters.push_back(fault_parameter(pre, i, FaultField::kType, type));
  const ParsedDistribution at = parse_distribution(d, d.child(e, pre, "at_s"), pre + ".at_s", nullptr);
  const double duration = rules.duration;
  check_support(d, at, "a time within the run [0, duration_s) = [0, " + fmt_g(duration) + ") s",
                [duration](double v) { return v >= 0.0 && v < duration; });
  c.parameters.push_back(fault_parameter(pre, i, FaultField::kAtS, at));
  for (const FaultKey& fk : kFaultKeys) {
    if (fk.field == FaultField::kSurface || fk.field == FaultField::kType || fk.field == FaultField::kAtS) continue;
    const std::string key = pre + "." + fk.key;
    if (!fault_field_given(d, e, key, fk, types, type.dist.names)) continue;
    const std::vector<std::string>* names = fk.field == FaultField::kDirection ? &rules.directions
                                            : fk.field == FaultField::kMode    ? &rules.modes
                                                                               : nullptr;
    const ParsedDistribution dist = parse_distribution(d, e[fk.key], key, names);
    check_fault_field(d, fk.field, dist, types, reach);
    c.parameters.push_back(fault_parameter(pre, i, fk.field, dist));
  }
}

// Faults drawn per run, added to the base scenario's.
void read_faults(const Doc& d, const YAML::Node& r, const std::array<InnerLimits, kSurfaces>& inner, Campaign& c) {
  if (!r["faults"].IsDefined()) return;
  const YAML::Node list = r["faults"];
  if (!list.IsSequence()) d.fail("faults", "a list of fault dispersions {surface, type, at_s, ...} (or [])", list);
  FaultRules rules;
  rules.inner = inner;
  rules.duration = c.duration();
  for (std::size_t i = 0; i < list.size(); ++i) read_fault(d, list[i], i, rules, c);
  c.fault_count = static_cast<int>(list.size());
}

void read_envelope_period(const Doc& d, const YAML::Node& r, Campaign& c) {
  const double duration = c.duration();
  if (!r["envelope_period_s"].IsDefined()) {
    c.envelope_period_s = std::min(0.1, duration);
    return;
  }
  c.envelope_period_s = d.positive(r, "", "envelope_period_s");
  const double n = c.envelope_period_s / c.base.step_s;
  if (std::abs(n - std::round(n)) > 1e-6 || c.envelope_period_s > duration) {
    d.fail("envelope_period_s",
           "a whole number of steps of step_s (" + fmt_g(c.base.step_s) + " s), no longer than the run",
           r["envelope_period_s"]);
  }
}

void read_departure(const Doc& d, const YAML::Node& r, Campaign& c) {
  const YAML::Node dep = d.mapping(r, "", "departure");
  d.only_keys(dep, "departure", {"max_abs_alpha_deg", "max_abs_beta_deg", "max_abs_p_deg_s"});
  c.departure.max_abs_alpha_deg = d.positive(dep, "departure", "max_abs_alpha_deg");
  c.departure.max_abs_beta_deg = d.positive(dep, "departure", "max_abs_beta_deg");
  c.departure.max_abs_p_deg_s = d.positive(dep, "departure", "max_abs_p_deg_s");
}

// worst: real-valued metrics, each once, and how many runs to keep per metric.
void read_worst(const Doc& d, const YAML::Node& r, Campaign& c) {
  const YAML::Node w = d.mapping(r, "", "worst");
  d.only_keys(w, "worst", {"metrics", "runs_per_metric"});
  const YAML::Node m = d.child(w, "worst", "metrics");
  std::vector<std::string> known;
  for (const MetricField& f : metric_fields()) {
    if (f.kind == MetricKind::kReal) known.push_back(f.name);
  }
  if (!m.IsSequence() || m.size() == 0) d.fail("worst.metrics", "a non-empty list of metric names", m);
  for (std::size_t i = 0; i < m.size(); ++i) {
    const std::string k = "worst.metrics[" + std::to_string(i) + "]";
    if (!m[i].IsScalar() || std::find(known.begin(), known.end(), m[i].Scalar()) == known.end()) {
      d.fail(k, "one of " + list_names(known), m[i]);
    }
    if (std::find(c.worst_metrics.begin(), c.worst_metrics.end(), m[i].Scalar()) != c.worst_metrics.end()) {
      d.fail_msg(k, "'" + m[i].Scalar() + "' is listed twice");
    }
    c.worst_metrics.push_back(m[i].Scalar());
  }
  c.worst_runs_per_metric = d.integer(w, "worst", "runs_per_metric", 1, 100);
}

// What the runs depend on: the campaign and every file its scenarios are built from.
std::uint64_t fingerprint(const std::string& path, const Campaign& c) {
  std::uint64_t h = fnv1a64(read_text(path));
  std::vector<std::string> files = {c.base_scenario_file, c.aircraft_file, c.actuator_file};
  for (const Variant& v : c.variants) {
    files.push_back(v.controller_file);
    files.push_back(v.allocator_file);
  }
  for (const std::string& f : files) h = fnv1a64(read_text(f), fnv1a64(std::string(1, '\0'), h));
  return h;
}

}  // namespace

Campaign load_campaign(const std::string& path) {
  const Doc d(path);
  const YAML::Node& r = d.root();
  d.only_keys(r, "",
              {"name", "description", "base_scenario", "duration_s", "variants", "dispersions", "faults",
               "envelope_period_s", "departure", "worst"});
  Campaign c;
  c.source_file = path;
  read_name(d, r, c);
  const fs::path root = fs::absolute(fs::path(path)).parent_path().parent_path();
  read_base_scenario(d, r, root, c);
  read_duration(d, r, c);
  read_variants(d, r, root, c);
  const ParsedParameters parsed = read_dispersions(d, r);
  check_dispersions(d, parsed, c.base);
  const std::array<InnerLimits, kSurfaces> inner = inner_limits(d, parsed, c.base);
  for (const auto& entry : parsed) c.parameters.push_back(entry.first);
  read_faults(d, r, inner, c);
  read_envelope_period(d, r, c);
  read_departure(d, r, c);
  read_worst(d, r, c);
  c.fingerprint = fingerprint(path, c);
  return c;
}

}  // namespace fcs::campaign
