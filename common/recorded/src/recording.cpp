#include "fcs/recorded/recording.hpp"

#include "fcs/mcap/reader.hpp"
#include "fcs/node/parameters.hpp"
#include "fcs/node/samples.hpp"
#include "fcs/recorded/trace.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>

namespace fcs::recorded {

namespace {

std::string shortest(double v) {
  char buf[40];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// One channel's recorded type, flattened, with its leaves by path.
struct ChannelType {
  std::shared_ptr<idl::Schema> schema;
  const idl::Type* root = nullptr;
  std::vector<idl::Leaf> leaves;
  std::map<std::string, std::size_t> index;
  std::optional<LoopSlots> loop;
};

// A decoded sample's leaves by path; a leaf the recorded type lacks reads as zero / empty.
class Fields {
 public:
  Fields(const ChannelType& t, const std::vector<idl::Value>& v) : t_(t), v_(v) {}
  const idl::Value* at(const std::string& path) const {
    const auto it = t_.index.find(path);
    return it == t_.index.end() ? nullptr : &v_[it->second];
  }
  double number(const std::string& path) const {
    const idl::Value* x = at(path);
    return x ? number_of(*x) : 0.0;
  }
  std::int64_t integer(const std::string& path) const {
    const idl::Value* x = at(path);
    return x ? integer_of(*x) : 0;
  }
  std::uint64_t unsigned_integer(const std::string& path) const {
    const idl::Value* x = at(path);
    if (!x) return 0;
    return x->kind == idl::Kind::Int16 || x->kind == idl::Kind::Int32 || x->kind == idl::Kind::Int64
               ? static_cast<std::uint64_t>(x->i)
               : x->u;
  }
  bool boolean(const std::string& path) const {
    const idl::Value* x = at(path);
    return x && (x->kind == idl::Kind::Bool ? x->b : x->u != 0);
  }
  std::string text(const std::string& path) const {
    const idl::Value* x = at(path);
    return x ? x->s : std::string();
  }
  // An enum by its enumerator's name; `fallback` when absent or unknown to this build's IDL.
  template <class E>
  E enumerator(const std::string& path, std::optional<E> (*from_name)(std::string_view), E fallback) const {
    return from_name(text(path)).value_or(fallback);
  }

 private:
  const ChannelType& t_;
  const std::vector<idl::Value>& v_;
};

bus::FaultCommand fault_command_of(const Fields& f) {
  bus::FaultCommand c;
  c.surface = f.text("surface");
  c.command_id = f.unsigned_integer("command_id");
  // An enumerator this build does not know reads as one past the last: fault_request_of refuses it.
  c.type = f.enumerator("type", &bus::FaultType_from_name, static_cast<bus::FaultType>(bus::kFaultTypeCount));
  c.activation_time_s = f.number("activation_time_s");
  c.duration_s = f.number("duration_s");
  c.stuck_at_given_angle = f.boolean("stuck_at_given_angle");
  c.stuck_angle_rad = f.number("stuck_angle_rad");
  c.hardover_direction = f.enumerator("hardover_direction", &bus::HardoverDirection_from_name,
                                      static_cast<bus::HardoverDirection>(bus::kHardoverDirectionCount));
  c.factor = f.number("factor");
  c.bias_rad = f.number("bias_rad");
  c.growth_rad = f.number("growth_rad");
  c.oscillation_mode = f.enumerator("oscillation_mode", &bus::OscillationMode_from_name,
                                    static_cast<bus::OscillationMode>(bus::kOscillationModeCount));
  c.oscillation_amplitude_rad = f.number("oscillation_amplitude_rad");
  c.oscillation_frequency_hz = f.number("oscillation_frequency_hz");
  return c;
}

HealthReport health_of(const Fields& f) {
  HealthReport h;
  h.surface = surface_index(f.text("surface"));
  h.step = f.integer("step");
  h.active_fault = f.enumerator("active_fault", &bus::FaultType_from_name, bus::FaultType::FAULT_NONE);
  h.fault_command_id = f.unsigned_integer("fault_command_id");
  h.last_command_id = f.unsigned_integer("last_command_id");
  h.last_command_refused = f.boolean("last_command_refused");
  return h;
}

bus::ParameterAck parameter_ack_of(const Fields& f) {
  bus::ParameterAck a;
  a.request_id = f.unsigned_integer("request_id");
  a.service = f.text("service");
  a.key = f.text("key");
  a.outcome = f.enumerator("outcome", &bus::ParameterOutcome_from_name, bus::ParameterOutcome::PARAMETER_REFUSED);
  a.step = f.integer("step");
  a.sim_time_s = f.number("sim_time_s");
  a.setting.type = f.enumerator("setting.type", &bus::ParameterType_from_name, bus::ParameterType::PARAMETER_NUMBER);
  a.setting.value = f.number("setting.value");
  for (std::size_t k = 0; k < a.setting.values.size(); ++k)
    a.setting.values[k] = f.number("setting.values[" + std::to_string(k) + "]");
  a.setting.count = static_cast<std::uint32_t>(f.unsigned_integer("setting.count"));
  a.setting.name = f.text("setting.name");
  a.setting.unit = f.text("setting.unit");
  a.reason = f.text("reason");
  return a;
}

}  // namespace

Recording read_recording(const std::string& path) {
  Recording out;
  out.path = path;
  std::unique_ptr<mcap::Reader> reader;
  try {
    reader = std::make_unique<mcap::Reader>(path);
  } catch (const mcap::ReadError& e) {
    throw std::runtime_error(e.what());
  }
  std::map<std::uint16_t, std::shared_ptr<idl::Schema>> schemas;
  std::map<std::uint16_t, std::optional<ChannelType>> channels;  // nullopt: not decodable
  std::vector<idl::Value> values;
  LoopTrace loop([&](const LoopTrace::Step& s) { out.trace.push_back(s.row); });

  const auto channel_type = [&](const mcap::Message& m) -> const ChannelType* {
    auto it = channels.find(m.channel->id);
    if (it != channels.end()) return it->second ? &*it->second : nullptr;
    std::optional<ChannelType> t;
    const mcap::Schema* s = m.schema;
    if (s != nullptr && s->encoding == "omgidl" && m.channel->message_encoding == "cdr") {
      try {
        auto& parsed = schemas[s->id];
        if (!parsed) parsed = std::make_shared<idl::Schema>(s->data);
        const idl::Type* root = parsed->find(s->name);
        if (root != nullptr && root->kind == idl::Kind::Struct) {
          t.emplace();
          t->schema = parsed;
          t->root = root;
          t->leaves = idl::flatten(*root);
          for (std::size_t k = 0; k < t->leaves.size(); ++k) t->index.emplace(t->leaves[k].path, k);
          t->loop = loop_slots(m.channel->topic, t->leaves);
        }
      } catch (const idl::IdlError&) {
        t.reset();  // a schema that does not parse: the channel is not read (fcs-export says why)
      }
    }
    it = channels.emplace(m.channel->id, std::move(t)).first;
    return it->second ? &*it->second : nullptr;
  };

  const mcap::ReadResult result = reader->read([&](const mcap::Message& m) {
    const ChannelType* t = channel_type(m);
    if (t == nullptr || !idl::decode(*t->root, m.data, m.size, values) || values.size() != t->leaves.size()) return;
    const std::string& topic = m.channel->topic;
    if (t->loop) {
      loop.add(*t->loop, values, m.log_time);
      return;
    }
    const Fields f(*t, values);
    if (topic == "fcs/fault_command") {
      out.fault_commands.push_back(fault_command_of(f));
    } else if (topic == "fcs/surface_health") {
      out.health.push_back(health_of(f));
    } else if (topic == "fcs/parameter_ack") {
      out.parameter_acks.push_back(parameter_ack_of(f));
    } else if (topic == "fcs/service_status" && out.mode.empty()) {
      out.mode = f.text("mode");
    }
  });
  loop.finish();
  out.incomplete_steps = loop.incomplete_steps();
  out.messages = result.messages;
  if (!result.ok()) out.damage = result.describe();
  return out;
}

std::string degrees_text(double rad, bool* exact) {
  const double d0 = rad * kDegPerRad;
  // The loader reads d and flies d * kRadPerDeg: look among d0's neighbours for one that gives rad.
  double below = d0, above = d0;
  for (int k = 0; k < 64; ++k) {
    if (below * kRadPerDeg == rad) {
      if (exact) *exact = true;
      return shortest(below);
    }
    if (above * kRadPerDeg == rad) {
      if (exact) *exact = true;
      return shortest(above);
    }
    below = std::nextafter(below, -HUGE_VAL);
    above = std::nextafter(above, HUGE_VAL);
  }
  if (exact) *exact = false;
  return shortest(d0);
}

namespace {

const char* hardover_name(HardoverDirection d) {
  switch (d) {
    case HardoverDirection::kLatched:
      return "latched";
    case HardoverDirection::kUpper:
      return "upper";
    case HardoverDirection::kLower:
      return "lower";
  }
  return "latched";
}

// The scenario file's keys for a fault spec (those its type takes), angles in degrees.
std::vector<std::pair<std::string, std::string>> fault_yaml(const std::string& surface, const FaultSpec& f,
                                                            std::vector<std::string>& inexact) {
  std::vector<std::pair<std::string, std::string>> y = {
      {"surface", surface}, {"type", fault_type_name(f.type)}, {"at_s", shortest(f.activation_s)}, {"id", f.id}};
  if (f.duration_s > 0.0) y.emplace_back("duration_s", shortest(f.duration_s));
  const auto degrees = [&](const char* key, double rad) {
    bool exact = true;
    y.emplace_back(key, degrees_text(rad, &exact));
    if (!exact) inexact.emplace_back(key);
  };
  switch (f.type) {
    case FaultType::kStuck:
      if (f.angle_rad) degrees("angle_deg", *f.angle_rad);
      break;
    case FaultType::kHardover:
      y.emplace_back("direction", hardover_name(f.hardover));
      break;
    case FaultType::kLossOfEffectiveness:
    case FaultType::kRateDegradation:
      y.emplace_back("factor", shortest(f.factor));
      break;
    case FaultType::kBias:
      degrees("bias_deg", f.bias_rad);
      break;
    case FaultType::kDeadzoneGrowth:
    case FaultType::kBacklashGrowth:
      degrees("growth_deg", f.growth_rad);
      break;
    case FaultType::kOscillation:
      degrees("amplitude_deg", f.amplitude_rad);
      y.emplace_back("frequency_hz", shortest(f.frequency_hz));
      y.emplace_back("mode", f.oscillation == OscillationMode::kSolid ? "solid" : "liquid");
      break;
    case FaultType::kFloat:
      break;
  }
  return y;
}

// The first health report of `surface` matching `pred`, after position `from` of the list.
template <class Pred>
const HealthReport* first_health(const Recording& r, int surface, std::size_t from, Pred pred,
                                 std::size_t* at = nullptr) {
  for (std::size_t k = from; k < r.health.size(); ++k) {
    if (r.health[k].surface == surface && pred(r.health[k])) {
      if (at) *at = k;
      return &r.health[k];
    }
  }
  return nullptr;
}

void reconstruct_faults(const Recording& r, const Scenario& s, Reconstruction& out) {
  std::set<std::uint64_t> seen;
  struct Clear {
    int surface;
    std::uint64_t id;
    std::int64_t step;  // the last step flown when it arrived: the fault is gone from the next one
  };
  std::vector<Clear> clears;
  for (const bus::FaultCommand& c : r.fault_commands) {
    if (!seen.insert(c.command_id).second) continue;
    const node::FaultRequest q = node::fault_request_of(c);
    const std::string what = fmt::format("fault command {} ({} on {})", c.command_id,
                                         q.clear ? "clear" : node::fault_type_msg_name(c.type), c.surface);
    if (!q.error.empty()) {
      out.notes.push_back(what + ": left out: " + q.error);
      continue;
    }
    std::size_t ack_at = 0;
    const HealthReport* ack = first_health(
        r, q.surface, 0, [&](const HealthReport& h) { return h.last_command_id == c.command_id; }, &ack_at);
    if (ack == nullptr) {
      out.notes.push_back(what + ": left out: actuator_bank never acknowledged it in the recording");
      continue;
    }
    if (ack->last_command_refused) {
      out.notes.push_back(what + ": left out: actuator_bank refused it");
      continue;
    }
    if (q.clear) {
      clears.push_back({q.surface, c.command_id, ack->step});
      continue;
    }
    const HealthReport* on = first_health(r, q.surface, ack_at, [&](const HealthReport& h) {
      return h.fault_command_id == c.command_id && h.active_fault != bus::FaultType::FAULT_NONE;
    });
    if (on == nullptr) {
      out.notes.push_back(what +
                          ": left out: it never took effect in the recording (cleared or replaced before "
                          "its time, or due after the recording ends)");
      continue;
    }
    FaultEntry e;
    e.command_id = c.command_id;
    e.surface = q.surface;
    e.step = on->step;
    e.spec = q.spec;
    const double t_on = step_time(on->step, s.step_s);
    const double t_before = step_time(on->step - 1, s.step_s);
    const bool on_time = e.spec.activation_s <= t_on && (on->step == 0 || e.spec.activation_s > t_before);
    if (!on_time) {
      // It arrived after its activation time: the run installed it at the next step, which is
      // where the re-flight starts it; its end stays where it was.
      const double late_s = t_on - e.spec.activation_s;
      if (e.spec.duration_s > 0.0) e.spec.duration_s = std::max(e.spec.activation_s + e.spec.duration_s - t_on, 0.0);
      std::string why = fmt::format(
          "{}: due at {} s, it took effect at step {} (t = {} s, {} s late): re-flown from "
          "there",
          what, shortest(c.activation_time_s), on->step, shortest(t_on), shortest(late_s));
      if (e.spec.type == FaultType::kOscillation) why += "; its oscillation's phase is not the run's";
      out.notes.push_back(why);
      e.spec.activation_s = t_on;
    }
    out.faults.push_back(std::move(e));
  }
  std::stable_sort(out.faults.begin(), out.faults.end(),
                   [](const FaultEntry& a, const FaultEntry& b) { return a.step < b.step; });
  // A clear ends the fault in force on its surface after the step it arrived at: the entry lasts
  // to halfway between that step and the next.
  for (const Clear& c : clears) {
    FaultEntry* in_force = nullptr;
    for (FaultEntry& e : out.faults)
      if (e.surface == c.surface && e.step <= c.step) in_force = &e;
    if (in_force == nullptr) {
      out.notes.push_back(
          fmt::format("fault command {} (clear on {}) at step {}: no fault command was in force there; "
                      "a fault of the scenario itself is not cleared in the re-flight",
                      c.id, kSurfaceNames[static_cast<std::size_t>(c.surface)], c.step));
      continue;
    }
    const double end_s = 0.5 * (step_time(c.step, s.step_s) + step_time(c.step + 1, s.step_s));
    const double duration_s = end_s - in_force->spec.activation_s;
    if (in_force->spec.duration_s <= 0.0 || duration_s < in_force->spec.duration_s)
      in_force->spec.duration_s = duration_s;
  }
  for (FaultEntry& e : out.faults) {
    std::vector<std::string> inexact;
    e.yaml = fault_yaml(std::string(kSurfaceNames[static_cast<std::size_t>(e.surface)]), e.spec, inexact);
    for (const std::string& key : inexact)
      out.notes.push_back(
          fmt::format("fault command {}: no {} text loads back to its radians exactly; the nearest "
                      "is used",
                      e.command_id, key));
  }
}

void reconstruct_changes(const Recording& r, Reconstruction& out) {
  std::set<std::uint64_t> applied;
  std::map<std::uint64_t, const bus::ParameterAck*> scheduled;
  for (const bus::ParameterAck& a : r.parameter_acks) {
    if (a.outcome == bus::ParameterOutcome::PARAMETER_SCHEDULED) {
      scheduled.emplace(a.request_id, &a);
      continue;
    }
    if (a.outcome == bus::ParameterOutcome::PARAMETER_REFUSED) {
      out.notes.push_back(fmt::format("parameter request {} ({}): refused by {} in the run ({}); nothing changed",
                                      a.request_id, a.key, a.service, a.reason));
      continue;
    }
    if (!applied.insert(a.request_id).second) continue;  // a hot standby applies its twin's requests too
    ChangeEntry e;
    e.request_id = a.request_id;
    e.service = a.service;
    e.change.step = a.step;
    e.change.key = a.key;
    e.change.value = node::tunable_value_of(a.setting);
    e.change.request_id = a.request_id;
    e.change.source = "request " + std::to_string(a.request_id) + " of the recording";
    out.changes.push_back(std::move(e));
  }
  for (const auto& [id, a] : scheduled)
    if (applied.count(id) == 0)
      out.notes.push_back(
          fmt::format("parameter request {} ({} from step {}): scheduled, but the recording never "
                      "shows it applied; left out",
                      id, a->key, a->step));
  std::stable_sort(out.changes.begin(), out.changes.end(),
                   [](const ChangeEntry& a, const ChangeEntry& b) { return a.change.step < b.change.step; });
}

}  // namespace

Reconstruction reconstruct(const Recording& r, const Scenario& scenario) {
  Reconstruction out;
  reconstruct_faults(r, scenario, out);
  reconstruct_changes(r, out);
  return out;
}

}  // namespace fcs::recorded
