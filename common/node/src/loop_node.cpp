#include "fcs/node/loop_node.hpp"

#include "fcs/trace.hpp"

#include <fmt/format.h>

#include <string_view>

namespace fcs::node {

bus::RunShape run_shape(const Scenario& scenario, bool standby_controller) {
  bus::RunShape s;
  s.standby_controller = standby_controller;
  s.fdir = scenario.fdir.enabled();
  for (const FdirWatch& w : scenario.fdir.watches)
    s.fdir_reads_aircraft_state |= s.fdir && w.topic == topic::kAircraftState;
  s.detected_reconfiguration = scenario.allocator.reconfiguration == Reconfiguration::kDetected;
  s.truth_reconfiguration = scenario.allocator.reconfiguration == Reconfiguration::kTruth;
  return s;
}

LoopNode::LoopNode(std::string name, const Scenario& scenario, Mode mode, const NodeSettings& settings, NodeIo& io)
    : name_(std::move(name)), scenario_(scenario), mode_(mode), settings_(settings), io_(io) {}

LoopNode::Input& LoopNode::add_input(const char* topic_name) {
  inputs_.push_back(Input{topic_name, StepGate(scenario_.steps(), scenario_.step_s, lockstep()),
                          InputWatch(topic_name, std::string(topic_producer(topic_name)))});
  return inputs_.back();
}

LoopNode::Input* LoopNode::find(const char* topic_name) {
  for (Input& i : inputs_) {
    if (std::string_view(i.topic) == topic_name) return &i;
  }
  return nullptr;
}

const LoopNode::Input* LoopNode::find(const char* topic_name) const {
  for (const Input& i : inputs_) {
    if (std::string_view(i.topic) == topic_name) return &i;
  }
  return nullptr;
}

void LoopNode::set_input_deadline_ms(const char* topic_name, double ms) {
  if (Input* i = find(topic_name)) i->watch.set_deadline_ms(ms);
}

bool LoopNode::input_lost(const char* topic_name) const {
  const Input* i = find(topic_name);
  return i != nullptr && i->watch.lost();
}

bool LoopNode::admit(Input& input, std::int64_t step, double t_s, TimePoint received) {
  if (auto v = input.gate.check(step, t_s)) {
    io_.reject(input.topic, *v);
    return false;
  }
  input.gate.accept(step);
  if (auto gap_ms = input.watch.accepted(received)) {
    if (input.watch.gaps() <= static_cast<std::uint64_t>(settings_.input_gap_log_limit)) {
      const std::string text =
          fmt::format("{} from {} back after {:.1f} ms", input.topic, input.watch.producer(), *gap_ms);
      io_.log(LogLevel::kInfo, name_ + ": " + text);
      if (input.watch.gaps() <= static_cast<std::uint64_t>(settings_.input_gap_event_limit))
        raise(EventId::kInputReturned, Severity::kInfo, step, -1, text, input.topic);
    }
    on_input_back(input.topic, *gap_ms);
  }
  return true;
}

void LoopNode::input_deadline_missed(const char* topic_name) {
  Input* i = find(topic_name);
  if (i == nullptr) return;
  const TimePoint now = io_.now();
  if (!i->watch.deadline_missed(now)) return;
  const auto limit = static_cast<std::uint64_t>(settings_.input_gap_log_limit);
  if (i->watch.gaps() <= limit) {
    const std::string text =
        fmt::format("{} from {} missing: {:.1f} ms without a sample (deadline {:.1f} ms)", i->topic,
                    i->watch.producer(), milliseconds_between(i->watch.last(), now), i->watch.deadline_ms());
    io_.log(LogLevel::kWarn, name_ + ": " + text);
    if (i->watch.gaps() <= static_cast<std::uint64_t>(settings_.input_gap_event_limit))
      raise(EventId::kInputLost, Severity::kWarning, i->gate.last(), -1, text, i->topic);
  } else if (i->watch.gaps() == limit + 1) {
    io_.log(LogLevel::kWarn, fmt::format("{}: further gaps on {} are counted, not logged", name_, i->topic));
  }
  on_input_lost(i->topic);
}

std::string LoopNode::input_gap_summary() const {
  std::string s;
  for (const Input& i : inputs_) {
    if (!s.empty()) s += ", ";
    s += fmt::format("{} {} (longest {:.1f} ms)", i.topic, i.watch.gaps(), i.watch.longest_gap_ms());
  }
  return s.empty() ? "none" : s;
}

Tunables& LoopNode::enable_parameters() {
  if (!tunables_) {
    tunables_ = std::make_unique<Tunables>(name_, scenario_, mode_, io_);
    tunables_->declare(ports_);
  }
  return *tunables_;
}

double LoopNode::span_dt(std::int64_t k, std::int64_t last) const {
  if (lockstep() || last < 0) return scenario_.step_s;
  return static_cast<double>(k - last) * scenario_.step_s;
}

void LoopNode::raise(EventId id, Severity severity, std::int64_t step, int surface, std::string text,
                     std::string condition) {
  EventRecord e;
  e.id = id;
  e.severity = severity;
  e.source = name_;
  e.step = step;
  e.t_s = step >= 0 ? static_cast<double>(step) * scenario_.step_s : 0.0;
  e.surface = surface;
  e.text = std::move(text);
  e.condition = std::move(condition);
  io_.event(e);
}

}  // namespace fcs::node
