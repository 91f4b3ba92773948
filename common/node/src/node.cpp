#include "fcs/node/node.hpp"

#include "fcs/trace.hpp"

#include <algorithm>

namespace fcs::node {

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

}  // namespace fcs::node
