// Sample validation (SPEC §9): a loop sample that is NaN/Inf, out of range, stale, duplicate or (in
// lockstep) ahead of the next expected step is rejected -- counted, logged and never applied.
#pragma once

#include "fcs/config/services.hpp"
#include "fcs/idl/fcs.h"

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace fcs::service {

enum class Rejection { kNonFinite, kOutOfRange, kStale, kDuplicate, kOutOfSequence, kMalformed, kUnexpectedWriter };
inline constexpr int kRejectionKinds = 7;
const char* rejection_name(Rejection r);

struct RejectionCounters {
  std::array<std::uint64_t, kRejectionKinds> by_kind{};
  void add(Rejection r) { ++by_kind[static_cast<std::size_t>(r)]; }
  std::uint64_t operator[](Rejection r) const { return by_kind[static_cast<std::size_t>(r)]; }
  std::uint64_t total() const;
  RejectionCounters& operator+=(const RejectionCounters& o);
  // "non_finite=0 out_of_range=3 stale=0 duplicate=0 out_of_sequence=0 malformed=0 unexpected_writer=0"
  std::string summary() const;
};

struct Verdict {
  Rejection reason;
  std::string why;  // what was wrong, for the log
};

// Value checks: every number finite and within the configured plausibility bounds.
std::optional<Verdict> check_values(const msg::AircraftState& s, const config::SampleLimits& l);
std::optional<Verdict> check_values(const msg::Reference& s, const config::SampleLimits& l);
std::optional<Verdict> check_values(const msg::VirtualCommand& s, const config::SampleLimits& l);
std::optional<Verdict> check_values(const msg::SurfaceCommand& s, const config::SampleLimits& l);
std::optional<Verdict> check_values(const msg::SurfaceState& s, const config::SampleLimits& l);

// Who may write (SPEC §2, §9): a loop topic has one producer, and a sample from a participant of
// any other name -- a second publisher on the topic -- is rejected (kUnexpectedWriter), however
// plausible its values. `participant` is the writing participant's name ("" if not discovered).
std::optional<Verdict> check_writer(const char* topic_name, const std::string& participant);

// The step discipline of one input stream. A step is accepted once, in increasing order, within
// [0, steps) and no later than `ceiling`, and only with its own sim time t_k = step_time(k, dt)
// (bit for bit: every process computes it the same way). In lockstep it must also be exactly the
// next step after the last accepted one. The checks that depend on the sample alone (step within
// the run, its sim time) come first, so that a wrong time is out_of_range whatever the stream's state.
class StepGate {
 public:
  StepGate(std::int64_t steps, double dt_s, bool lockstep) : steps_(steps), dt_s_(dt_s), lockstep_(lockstep) {}
  std::optional<Verdict> check(std::int64_t step, double sim_time_s) const;
  void accept(std::int64_t step) { last_ = step; }
  // No step beyond `step` is accepted (the plant: no answer for a state not yet published).
  void set_ceiling(std::int64_t step) { ceiling_ = step; }
  std::int64_t last() const { return last_; }

 private:
  std::int64_t steps_;
  double dt_s_;
  bool lockstep_;
  std::int64_t last_ = -1;
  std::int64_t ceiling_ = INT64_MAX;
};

}  // namespace fcs::service
