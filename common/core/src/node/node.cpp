#include "fcs/node/node.hpp"

#include "fcs/trace.hpp"

#include <algorithm>
#include <cstdio>

namespace fcs::node {

std::string_view mode_name(Mode mode) { return mode == Mode::kLockstep ? "lockstep" : "realtime"; }

const char* state_name(ServiceState s) {
  switch (s) {
    case ServiceState::kStarting:
      return "STARTING";
    case ServiceState::kReady:
      return "READY";
    case ServiceState::kRunning:
      return "RUNNING";
    case ServiceState::kFailsafe:
      return "FAILSAFE";
    case ServiceState::kFinished:
      return "FINISHED";
    case ServiceState::kFailed:
      return "FAILED";
    case ServiceState::kStopped:
      return "STOPPED";
  }
  return "UNKNOWN";
}

const char* rejection_name(Rejection r) {
  switch (r) {
    case Rejection::kNonFinite:
      return "non_finite";
    case Rejection::kOutOfRange:
      return "out_of_range";
    case Rejection::kStale:
      return "stale";
    case Rejection::kDuplicate:
      return "duplicate";
    case Rejection::kOutOfSequence:
      return "out_of_sequence";
    case Rejection::kMalformed:
      return "malformed";
    case Rejection::kUnexpectedWriter:
      return "unexpected_writer";
  }
  return "unknown";
}

std::uint64_t RejectionCounters::total() const {
  std::uint64_t n = 0;
  for (auto c : by_kind) n += c;
  return n;
}

RejectionCounters& RejectionCounters::operator+=(const RejectionCounters& o) {
  for (std::size_t i = 0; i < by_kind.size(); ++i) by_kind[i] += o.by_kind[i];
  return *this;
}

std::string RejectionCounters::summary() const {
  std::string s;
  for (int i = 0; i < kRejectionKinds; ++i) {
    if (i) s += ' ';
    s += rejection_name(static_cast<Rejection>(i));
    s += '=';
    s += std::to_string(by_kind[static_cast<std::size_t>(i)]);
  }
  return s;
}

std::string exact_number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::optional<Verdict> StepGate::check(std::int64_t step, double sim_time_s) const {
  const std::string k = "step " + std::to_string(step);
  if (step < 0 || step >= steps_) {
    return Verdict{Rejection::kOutOfRange, k + " outside the run's [0, " + std::to_string(steps_) + ")"};
  }
  if (sim_time_s != step_time(step, dt_s_)) {
    return Verdict{Rejection::kOutOfRange, k + " with sim time " + exact_number(sim_time_s) +
                                               " s, not t_k = " + exact_number(step_time(step, dt_s_)) + " s"};
  }
  if (step == last_) return Verdict{Rejection::kDuplicate, k + " already accepted"};
  if (step < last_)
    return Verdict{Rejection::kStale, k + " older than the last accepted step " + std::to_string(last_)};
  if (step > ceiling_) {
    return Verdict{Rejection::kOutOfRange,
                   k + " ahead of the latest aircraft state (step " + std::to_string(ceiling_) + ")"};
  }
  if (lockstep_ && step != last_ + 1) {
    return Verdict{Rejection::kOutOfSequence, k + " while step " + std::to_string(last_ + 1) + " is expected"};
  }
  return std::nullopt;
}

std::optional<double> InputWatch::accepted(TimePoint received) {
  const TimePoint previous = last_;
  last_ = received;
  started_ = true;
  if (!lost_) return std::nullopt;
  lost_ = false;
  const double gap_ms = milliseconds_between(previous, received);
  longest_gap_ms_ = std::max(longest_gap_ms_, gap_ms);
  return gap_ms;
}

bool InputWatch::deadline_missed(TimePoint now) {
  if (!started_ || lost_) return false;
  if (milliseconds_between(last_, now) < deadline_ms_) return false;
  lost_ = true;
  ++gaps_;
  return true;
}

const char* event_name(EventId id) {
  static constexpr const char* kNames[kEventIds] = {
      "fault_detected",   "fault_reclassified", "fault_recovered",    "failsafe_entered", "failsafe_exited",
      "standby_takeover", "command_rejected",   "allocator_switched", "watch_fired",      "watch_cleared",
      "watch_stale",      "input_lost",         "input_returned",     "peer_lost",        "peer_returned"};
  return kNames[static_cast<int>(id)];
}

namespace {
constexpr const char* kSeverityNames[kSeverities] = {"info", "warning", "error", "critical"};
}  // namespace

const char* severity_name(Severity s) { return kSeverityNames[static_cast<int>(s)]; }

std::optional<Severity> severity_from_name(const std::string& name) {
  for (int i = 0; i < kSeverities; ++i)
    if (name == kSeverityNames[i]) return static_cast<Severity>(i);
  return std::nullopt;
}

}  // namespace fcs::node
