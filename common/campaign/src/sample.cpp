#include "fcs/campaign/sample.hpp"

#include "drawn.hpp"
#include "fcs/campaign/random.hpp"
#include "fcs/fault.hpp"
#include "tree.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <optional>
#include <stdexcept>

namespace fcs::campaign {

namespace {

Value draw(const Distribution& d, RandomStream& r) {
  Value v;
  if (d.of_names) {
    v.kind = Value::Kind::kName;
    v.name = d.names[d.kind == DistributionKind::kFixed ? 0 : draw_choice(r, d.weights)];
    return v;
  }
  v.kind = Value::Kind::kNumber;
  switch (d.kind) {
    case DistributionKind::kFixed:
      v.number = d.min;
      break;
    case DistributionKind::kUniform:
      v.number = draw_uniform(r, d.min, d.max);
      break;
    case DistributionKind::kNormal:
      v.number = draw_truncated_normal(r, d.mean, d.sigma, d.min, d.max);
      break;
    case DistributionKind::kChoice:
      v.number = d.values[draw_choice(r, d.weights)];
      break;
  }
  return v;
}

}  // namespace

namespace detail {

double setting_value(const Campaign& c, const Setting& s, double x) {
  switch (s.how) {
    case Setting::How::kValue:
      break;
    case Setting::How::kNegated:
      return -x;
    case Setting::How::kScaled:
      return config::tree::number(c.base, *s.tree) * x;
  }
  return x;
}

std::vector<std::pair<std::string, std::string>> drawn_fault(const Campaign& c, const Sample& sample, std::size_t k) {
  std::vector<std::pair<std::string, std::string>> f;
  for (std::size_t i = 0; i < c.parameters.size(); ++i) {
    const Parameter& p = c.parameters[i];
    const Value& val = sample.values[i];
    if (p.fault != static_cast<int>(k) || val.kind == Value::Kind::kNone) continue;
    f.emplace_back(p.fault_key, format_value(val));
    if (p.fault_key == "type") f.emplace_back("id", "campaign-fault-" + std::to_string(k));
  }
  return f;
}

}  // namespace detail

std::string format_number(double v) {
  char buf[40];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string format_value(const Value& v) {
  switch (v.kind) {
    case Value::Kind::kNone:
      return "";
    case Value::Kind::kNumber:
      return format_number(v.number);
    case Value::Kind::kName:
      return v.name;
  }
  return "";
}

std::string run_label(std::int64_t run) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "run-%06lld", static_cast<long long>(run));
  return buf;
}

std::string run_scenario_name(const Campaign& c, std::int64_t run, std::size_t variant) {
  return c.name + "-" + run_label(run) + "-" + c.variants[variant].name;
}

Sample draw_sample(const Campaign& c, std::uint64_t seed, std::int64_t run) {
  Sample s;
  s.seed = seed;
  s.run = run;
  s.values.reserve(c.parameters.size());
  for (const Parameter& p : c.parameters) {
    RandomStream stream(seed, run, p.name);
    s.values.push_back(draw(p.distribution, stream));
  }
  // A fault's magnitudes count only for the type drawn.
  std::vector<std::optional<FaultType>> types(static_cast<std::size_t>(c.fault_count));
  for (std::size_t i = 0; i < c.parameters.size(); ++i) {
    const Parameter& p = c.parameters[i];
    if (p.fault >= 0 && p.fault_key == "type")
      types[static_cast<std::size_t>(p.fault)] = fault_type_from_name(s.values[i].name);
  }
  for (std::size_t i = 0; i < c.parameters.size(); ++i) {
    const Parameter& p = c.parameters[i];
    if (p.fault < 0 || p.read_by.empty()) continue;
    const auto& type = types[static_cast<std::size_t>(p.fault)];
    if (type && std::find(p.read_by.begin(), p.read_by.end(), *type) == p.read_by.end()) s.values[i] = Value{};
  }
  return s;
}

Scenario scenario_for(const Campaign& c, const Sample& sample, std::size_t variant) {
  if (sample.values.size() != c.parameters.size())
    throw std::invalid_argument("sample does not match the campaign's parameters");
  const Variant& v = c.variants.at(variant);
  Scenario s = c.base;
  s.name = run_scenario_name(c, sample.run, variant);
  if (c.duration_s) s.duration_s = *c.duration_s;
  s.controller = v.controller_config;
  s.allocator = v.allocator_config;
  s.fdir = v.fdir_config;
  for (std::size_t i = 0; i < c.parameters.size(); ++i) {
    const Parameter& p = c.parameters[i];
    for (const Setting& set : p.sets) {
      config::tree::set_number(s, *set.tree, detail::setting_value(c, set, sample.values[i].number));
    }
  }
  // The drawn faults after the base scenario's, as the loader reads the entries the scenario tree
  // writes for them; std::invalid_argument when the core refuses one against the dispersed
  // aircraft's limits.
  for (std::size_t k = 0; k < static_cast<std::size_t>(c.fault_count); ++k) {
    config::tree::append_entry(s, "faults", detail::drawn_fault(c, sample, k));
    const ScheduledFault& f = s.faults.back();
    const std::string why = validate_fault(f.spec, s.aircraft.limits[static_cast<std::size_t>(f.surface)]);
    if (!why.empty()) {
      throw std::invalid_argument("faults[" + std::to_string(k) + "]: " + why + " (surface " +
                                  std::string(kSurfaceNames[static_cast<std::size_t>(f.surface)]) + ")");
    }
  }
  return s;
}

}  // namespace fcs::campaign
