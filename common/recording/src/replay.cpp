#include "fcs/recording/replay.hpp"

#include "fcs/dds/raw.hpp"
#include "fcs/idl/fcs.h"

#include <algorithm>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace fcs::recording {

namespace topic = dds::topic;
namespace name = dds::name;

namespace {

bool contains(const std::vector<std::string>& v, std::string_view s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

bool contains(const std::vector<const TopicInfo*>& v, const TopicInfo* t) {
  return std::find(v.begin(), v.end(), t) != v.end();
}

// The service that publishes a topic; "" for those with no single publisher (fault commands come
// from fcs-fault, statuses and events from every service).
std::string producer_of(const TopicInfo& t) {
  if (t.name == topic::kSurfaceHealth) return std::string(name::kActuatorBank);
  if (t.keyed || t.name == topic::kEvent) return "";
  return std::string(dds::loop_topic_producer(t.name));
}

// Decodes a payload of `topic` into a T, with one generated type per topic and thread.
template <class T>
bool decode_as(const TopicInfo& t, const std::uint8_t* bytes, std::size_t size, T& out) {
  thread_local std::map<std::string, std::unique_ptr<eprosima::fastdds::dds::TopicDataType>> types;
  auto& type = types[t.name];
  if (!type) type = t.make_type();
  return dds::decode(*type, bytes, size, &out);
}

// Calls f(T{}) with the generated type of a loop topic; false for a topic without a step.
template <class F>
bool with_loop_type(const TopicInfo& t, F&& f) {
  if (t.name == topic::kAircraftState) return f(msg::AircraftState{});
  if (t.name == topic::kReference) return f(msg::Reference{});
  if (t.name == topic::kVirtualCommand) return f(msg::VirtualCommand{});
  if (t.name == topic::kSurfaceCommand) return f(msg::SurfaceCommand{});
  if (t.name == topic::kSurfaceState) return f(msg::SurfaceState{});
  if (t.name == topic::kSurfaceDiagnosis) return f(msg::SurfaceDiagnosis{});
  return false;
}

}  // namespace

std::vector<std::string> parse_service_list(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t");
    if (b == std::string::npos) continue;
    item = item.substr(b, item.find_last_not_of(" \t") - b + 1);
    std::replace(item.begin(), item.end(), '-', '_');  // "actuator-bank" as in the binary's name
    const bool known = std::any_of(bus::kAllServiceNames.begin(), bus::kAllServiceNames.end(),
                                   [&](std::string_view n) { return n == item; });
    if (!known) {
      std::string names;
      for (auto n : bus::kAllServiceNames) names += (names.empty() ? "" : ", ") + std::string(n);
      throw std::invalid_argument("unknown service '" + item + "' (FCS services: " + names + ")");
    }
    if (!contains(out, item)) out.push_back(item);
  }
  return out;
}

ReplayPlan plan_replay(const std::vector<std::string>& live, const std::vector<const TopicInfo*>& recorded,
                       const std::vector<const TopicInfo*>& requested, dds::Mode mode) {
  for (const auto& l : live) parse_service_list(l);  // throws for an unknown name
  const auto is_live = [&](const std::string& s) { return !s.empty() && contains(live, s); };
  ReplayPlan plan;
  for (const TopicInfo* t : requested) {
    if (!contains(recorded, t)) throw std::invalid_argument(t->name + " is not in the recording");
    if (is_live(producer_of(*t)))
      throw std::invalid_argument(t->name + " is published by the live " + producer_of(*t) +
                                  ", it cannot be replayed too");
  }
  // The services' answers to parameter requests are not replayed unless asked for: the replayed
  // requests (or the live services) make them anew.
  const auto answer = [](const TopicInfo* t) {
    return t->name == topic::kParameterAck || t->name == topic::kParameterValue;
  };
  for (const TopicInfo* t : requested.empty() ? recorded : requested)
    if (!is_live(producer_of(*t)) && !(requested.empty() && answer(t))) plan.replayed.push_back(t);
  for (const auto& t : topics())
    if (!t.keyed && is_live(producer_of(t))) plan.live_outputs.push_back(&t);
  const bool statuses = std::any_of(plan.replayed.begin(), plan.replayed.end(),
                                    [](const TopicInfo* t) { return t->name == topic::kServiceStatus; });

  for (std::string_view s : bus::kAllServiceNames) {
    const std::string svc(s);
    if (is_live(svc)) continue;
    StandIn in{svc, {}, {}};
    for (const TopicInfo* t : plan.replayed)
      if (producer_of(*t) == svc || (t->name == topic::kServiceStatus && statuses)) in.writes.push_back(t);
    for (const TopicInfo* t : plan.live_outputs)
      if (contains(dds::topic_readers(t->name, mode), svc)) in.reads.push_back(t);
    // A stand-in that would only carry statuses is still needed: its statuses are the service's.
    if (!in.writes.empty() || !in.reads.empty()) plan.stand_ins.push_back(std::move(in));
  }
  StandIn other{kReplayParticipant, {}, {}};
  // What no service's stand-in publishes (fault commands, events, the parameter topics) goes out
  // from this one, with the statuses.
  const auto written = [&](const TopicInfo* t) {
    return std::any_of(plan.stand_ins.begin(), plan.stand_ins.end(),
                       [&](const StandIn& in) { return contains(in.writes, t); });
  };
  for (const TopicInfo* t : plan.replayed)
    if (t->name == topic::kServiceStatus || !written(t)) other.writes.push_back(t);
  if (!other.writes.empty()) plan.stand_ins.push_back(std::move(other));

  for (const auto& l : live) {
    for (const auto& t : topics()) {
      // Keyed topics and those no service publishes (fault commands, events, parameter requests)
      // are occasional inputs: nothing waits for them.
      const std::string p = producer_of(t);
      const bool by_service =
          std::find(bus::kAllServiceNames.begin(), bus::kAllServiceNames.end(), p) != bus::kAllServiceNames.end();
      if (t.keyed || !by_service || !contains(dds::topic_readers(t.name, mode), l)) continue;
      if (is_live(producer_of(t)) || contains(plan.replayed, &t)) continue;
      plan.warnings.push_back("the live " + l + " reads " + t.name + ", which is neither replayed nor published by a " +
                              "live service: it will wait for it");
    }
  }
  return plan;
}

std::string status_sender(const std::uint8_t* bytes, std::size_t size) {
  const TopicInfo* t = find_topic(topic::kServiceStatus);
  msg::ServiceStatus s;
  if (t == nullptr || !decode_as(*t, bytes, size, s)) return "";
  return s.service().to_string();
}

std::optional<std::int64_t> loop_step(const TopicInfo& t, const std::uint8_t* bytes, std::size_t size) {
  std::optional<std::int64_t> step;
  with_loop_type(t, [&](auto sample) {
    if (decode_as(t, bytes, size, sample)) step = sample.step();
    return true;
  });
  return step;
}

bool same_sample(const TopicInfo& t, const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  bool same = false;
  with_loop_type(t, [&](auto x) {
    auto y = x;
    same = decode_as(t, a.data(), a.size(), x) && decode_as(t, b.data(), b.size(), y) && x == y;
    return true;
  });
  return same;
}

void ReorderBuffer::push(TimedMessage m) {
  newest_ns_ = std::max(newest_ns_, m.time_ns);
  heap_.push(std::move(m));
}

std::optional<TimedMessage> ReorderBuffer::pop(bool flush) {
  if (heap_.empty()) return std::nullopt;
  if (!flush && heap_.top().time_ns + window_ns_ > newest_ns_) return std::nullopt;
  TimedMessage m = heap_.top();
  heap_.pop();
  return m;
}

double ReplayClock::due_s(std::uint64_t time_ns) {
  if (!first_ns_) first_ns_ = time_ns;
  if (time_ns <= *first_ns_) return 0.0;
  return static_cast<double>(time_ns - *first_ns_) * 1e-9 / rate_;
}

void OutputComparison::expect(const TopicInfo& t, std::int64_t step, std::vector<std::uint8_t> bytes) {
  auto& p = topics_[t.name];
  p.topic = &t;
  p.recorded.emplace(step, std::move(bytes));
}

void OutputComparison::received(const TopicInfo& t, std::int64_t step, std::vector<std::uint8_t> bytes) {
  auto& p = topics_[t.name];
  p.topic = &t;
  if (!p.live.emplace(step, std::move(bytes)).second) ++p.repeated;
}

void OutputComparison::replayed_step(std::int64_t step) {
  first_step_ = first_step_ ? std::min(*first_step_, step) : step;
  last_step_ = last_step_ ? std::max(*last_step_, step) : step;
}

std::vector<OutputComparison::TopicResult> OutputComparison::results() const {
  std::vector<TopicResult> out;
  for (const auto& [topic_name, p] : topics_) {
    TopicResult r;
    r.topic = topic_name;
    r.received = p.live.size();
    r.repeated = p.repeated;
    for (const auto& [step, bytes] : p.recorded) {
      if (!first_step_ || step < *first_step_ || step > *last_step_) continue;
      ++r.expected;
      const auto it = p.live.find(step);
      if (it == p.live.end()) {
        ++r.missing;
      } else if (same_sample(*p.topic, bytes, it->second)) {
        ++r.equal;
      } else {
        ++r.differ;
        if (r.first_difference_step < 0) r.first_difference_step = step;
      }
    }
    for (const auto& [step, bytes] : p.live)
      if (p.recorded.count(step) == 0) ++r.unexpected;
    out.push_back(r);
  }
  return out;
}

bool OutputComparison::answered(std::int64_t step) const {
  for (const auto& [topic_name, p] : topics_)
    if (p.recorded.count(step) != 0 && p.live.count(step) == 0) return false;
  return true;
}

bool OutputComparison::complete() const {
  if (!first_step_) return true;
  for (const auto& [topic_name, p] : topics_)
    for (auto it = p.recorded.lower_bound(*first_step_); it != p.recorded.end() && it->first <= *last_step_; ++it)
      if (p.live.count(it->first) == 0) return false;
  return true;
}

}  // namespace fcs::recording
