#include "fcs/node/parameters.hpp"

#include "fcs/trace.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace fcs::node {

namespace {

constexpr std::size_t kSettingEntries = 8;  // idl/fcs.idl ParameterSetting values[8]

TunableValue::Type type_of(bus::ParameterType t) {
  switch (t) {
    case bus::ParameterType::PARAMETER_INTEGER:
      return TunableValue::Type::kInteger;
    case bus::ParameterType::PARAMETER_NUMBERS:
      return TunableValue::Type::kNumbers;
    case bus::ParameterType::PARAMETER_NAME:
      return TunableValue::Type::kName;
    case bus::ParameterType::PARAMETER_NUMBER:
      break;
  }
  return TunableValue::Type::kNumber;
}

bus::ParameterType type_msg(TunableValue::Type t) {
  switch (t) {
    case TunableValue::Type::kInteger:
      return bus::ParameterType::PARAMETER_INTEGER;
    case TunableValue::Type::kNumbers:
      return bus::ParameterType::PARAMETER_NUMBERS;
    case TunableValue::Type::kName:
      return bus::ParameterType::PARAMETER_NAME;
    case TunableValue::Type::kNumber:
      break;
  }
  return bus::ParameterType::PARAMETER_NUMBER;
}

}  // namespace

bus::ParameterSetting setting_sample(const TunableValue& v) {
  bus::ParameterSetting s;
  s.type = type_msg(v.type);
  s.value = v.number;
  s.count = static_cast<std::uint32_t>(std::min(v.numbers.size(), kSettingEntries));
  for (std::size_t i = 0; i < s.count; ++i) s.values[i] = v.numbers[i];
  s.name = v.name;
  s.unit = v.unit;
  return s;
}

TunableValue tunable_value_of(const bus::ParameterSetting& s) {
  TunableValue v;
  v.type = type_of(s.type);
  v.number = s.value;
  if (v.type == TunableValue::Type::kNumbers) {
    const std::size_t n = std::min<std::size_t>(s.count, kSettingEntries);
    v.numbers.assign(s.values.begin(), s.values.begin() + static_cast<std::ptrdiff_t>(n));
  }
  v.name = s.name;
  v.unit = s.unit;
  return v;
}

Tunables::Tunables(std::string service, const Scenario& scenario, Mode mode, NodeIo& io)
    : service_(std::move(service)), tuned_(scenario), mode_(mode), io_(io) {
  for (const ParameterChange& c : scenario.parameter_changes) {
    if (owns(c.key)) scheduled_.push_back(c);
  }
}

bool Tunables::owns(const std::string& key) const {
  const std::string owner = tuned_.parameters ? tuned_.parameters->owner(tuned_, key) : std::string(name::kPlant);
  return is_instance_of(service_, owner);
}

void Tunables::declare(Ports& ports) {
  ports.input<bus::ParameterRequest>(
      topic::kParameterRequest, [this](const bus::ParameterRequest& r, TimePoint) { on_request(r); },
      [this](const bus::ParameterRequest& r, const Verdict& why) { on_request(r, why); });
  ports.output(topic::kParameterAck, publish_ack);
  ports.output(topic::kParameterValue, publish_value);
}

std::vector<TunableKey> Tunables::keys() const {
  std::vector<TunableKey> out;
  if (!tuned_.parameters) return out;
  for (const TunableKey& k : tuned_.parameters->keys(tuned_))
    if (is_instance_of(service_, k.owner)) out.push_back(k);
  return out;
}

void Tunables::start() { publish_values(); }

void Tunables::publish_values() {
  if (!publish_value) return;
  for (const TunableKey& k : keys()) {
    bus::ParameterValue v;
    v.key = k.key;
    v.service = service_;
    v.setting = setting_sample(tuned_.parameters->value(tuned_, k.key));
    const auto since = since_.find(k.key);
    v.step = since == since_.end() ? -1 : since->second.first;
    v.request_id = since == since_.end() ? 0 : since->second.second;
    v.range = k.range;
    publish_value(v);
  }
}

void Tunables::ack(const ParameterChange& c, bus::ParameterOutcome outcome, std::int64_t step,
                   const std::string& text) {
  if (!publish_ack || c.request_id == 0) return;
  bus::ParameterAck a;
  a.request_id = c.request_id;
  a.service = service_;
  a.key = c.key;
  a.outcome = outcome;
  a.step = step;
  a.sim_time_s = step >= 0 ? step_time(step, tuned_.step_s) : 0.0;
  a.setting = setting_sample(c.value);
  a.reason = text;
  publish_ack(a);
}

void Tunables::refuse(const bus::ParameterRequest& r, const std::string& why, Rejection reason) {
  io_.reject(topic::kParameterRequest, Verdict{reason, "request " + std::to_string(r.request_id) + " refused: " + why});
  ParameterChange c;
  c.request_id = r.request_id;
  c.key = r.key;
  c.value = tunable_value_of(r.setting);
  ack(c, bus::ParameterOutcome::PARAMETER_REFUSED, boundary_, why);
}

void Tunables::on_request(const bus::ParameterRequest& r, const std::optional<Verdict>& invalid) {
  if (!owns(r.key) || !seen_.insert(r.request_id).second) return;
  if (invalid) return refuse(r, r.key + ": " + invalid->why, invalid->reason);
  if (!tuned_.parameters) return refuse(r, "this run's scenario was built in code: it has no tunable keys");
  ParameterChange c;
  c.key = r.key;
  c.value = tunable_value_of(r.setting);
  c.request_id = r.request_id;
  c.source = "request " + std::to_string(r.request_id);
  if (std::string why = tuned_.parameters->check(tuned_, c.key, c.value); !why.empty()) return refuse(r, why);
  if (veto) {
    if (std::string why = veto(c.key); !why.empty()) return refuse(r, why);
  }
  if (r.at_step < 0) {
    next_.push_back(std::move(c));
    return;
  }
  if (mode_ == Mode::kRealtime)
    return refuse(r, "a realtime run applies a change at its next step: the request may not name step " +
                         std::to_string(r.at_step) + " (that is for lockstep runs)");
  if (r.at_step <= boundary_)
    return refuse(r, fmt::format("step {} is flown already ({} is at step {})", r.at_step, service_, boundary_));
  if (r.at_step >= tuned_.steps())
    return refuse(r, fmt::format("step {} is beyond the run's last step {}", r.at_step, tuned_.steps() - 1));
  c.step = r.at_step;
  ack(c, bus::ParameterOutcome::PARAMETER_SCHEDULED, c.step, "scheduled from step " + std::to_string(c.step));
  const auto at = std::upper_bound(scheduled_.begin(), scheduled_.end(), c.step,
                                   [](std::int64_t s, const ParameterChange& x) { return s < x.step; });
  scheduled_.insert(at, std::move(c));
}

bool Tunables::apply(const ParameterChange& c, std::int64_t k) {
  // Checked again: a change before it in this run may have changed what it may be.
  std::string why = tuned_.parameters->check(tuned_, c.key, c.value);
  if (why.empty() && veto) why = veto(c.key);
  if (!why.empty()) {
    io_.log(LogLevel::kWarn, fmt::format("{}: {} ({}) not applied at step {}: {}", service_, c.key, c.source, k, why));
    if (c.request_id != 0) io_.reject(topic::kParameterRequest, Verdict{Rejection::kOutOfRange, why});
    ack(c, bus::ParameterOutcome::PARAMETER_REFUSED, k, why);
    return false;
  }
  const std::string was = tuned_.parameters->value(tuned_, c.key).text();
  tuned_.parameters->apply(tuned_, c.key, c.value);
  since_[c.key] = {k, c.request_id};
  const std::string text = fmt::format("{} = {} (was {}) from step {} ({})", c.key, c.value.text(), was, k, c.source);
  io_.log(LogLevel::kInfo, service_ + ": parameter " + text);
  EventRecord e;
  e.id = EventId::kParameterChanged;
  e.severity = Severity::kInfo;
  e.source = service_;
  e.step = k;
  e.t_s = step_time(k, tuned_.step_s);
  e.text = text;
  io_.event(e);
  ack(c, bus::ParameterOutcome::PARAMETER_APPLIED, k, c.key + " = " + c.value.text() + " (was " + was + ")");
  return true;
}

bool Tunables::at_boundary(std::int64_t k) {
  boundary_ = k;
  if (next_.empty() && (scheduled_.empty() || scheduled_.front().step > k)) return false;
  std::vector<ParameterChange> due;
  auto end = scheduled_.begin();
  while (end != scheduled_.end() && end->step <= k) ++end;
  due.assign(std::make_move_iterator(scheduled_.begin()), std::make_move_iterator(end));
  scheduled_.erase(scheduled_.begin(), end);
  for (ParameterChange& c : next_) due.push_back(std::move(c));
  next_.clear();
  bool changed = false;
  for (ParameterChange& c : due) {
    c.step = k;
    changed = apply(c, k) || changed;
  }
  if (changed) publish_values();
  return changed;
}

}  // namespace fcs::node
