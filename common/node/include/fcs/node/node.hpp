// What every node (a service's behaviour, without DDS and without a wall clock) is built from: the
// run mode and service states, the injected clock and output port (NodeIo), sample rejections, the
// step discipline of an input stream (StepGate) and the realtime gap watch of a loop input.
#pragma once

#include "fcs/bus/bus_table.hpp"
#include "fcs/bus/verdict.hpp"
#include "fcs/events.hpp"

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace fcs::node {

using Clock = std::chrono::steady_clock;  // the type of the time points a node is given; nodes never read it
using TimePoint = Clock::time_point;

inline double milliseconds_between(TimePoint from, TimePoint to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}
inline TimePoint after_ms(TimePoint t, double ms) {
  return t + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(ms));
}
inline double seconds_of(TimePoint t) { return std::chrono::duration<double>(t.time_since_epoch()).count(); }

// The bus's vocabulary, as the nodes use it.
using bus::Mode;
using bus::mode_name;
namespace topic = bus::topic;
namespace name = bus::name;
using bus::exact_number;
using bus::is_instance_of;
using bus::kAllServiceNames;
using bus::kRejectionKinds;
using bus::kServiceNames;
using bus::Rejection;
using bus::rejection_name;
using bus::RejectionCounters;
using bus::topic_info;
using bus::topic_producer;
using bus::Verdict;

// A service's state as fcs/service_status reports it.
enum class ServiceState { kStarting, kReady, kRunning, kFailsafe, kFinished, kFailed, kStopped };
const char* state_name(ServiceState s);
inline bool terminal(ServiceState s) {
  return s == ServiceState::kFinished || s == ServiceState::kFailed || s == ServiceState::kStopped;
}

// Exit codes of every service and of deploy/launch.sh.
namespace exit_code {
inline constexpr int kOk = 0;
inline constexpr int kFailed = 1;      // a service failed, or a peer it depends on did
inline constexpr int kConfig = 2;      // bad command line, missing or malformed scenario / config / QoS file
inline constexpr int kStalled = 3;     // startup matching or a lockstep step timed out
inline constexpr int kPeerFailed = 4;  // another service failed, stopped or went silent (it names the cause)
inline int interrupted(int signal_number) { return 128 + signal_number; }
}  // namespace exit_code

// The step discipline of one input stream (SPEC §9). A step is accepted once, in increasing order,
// within [0, steps) and no later than `ceiling`, and only with its own sim time t_k = step_time(k, dt)
// (bit for bit: every process computes it the same way). In lockstep it must also be exactly the
// next step after the last accepted one. The checks on the sample alone (step within the run, its
// sim time) come first, so that a wrong time is out_of_range whatever the stream's state.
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

enum class LogLevel { kInfo, kWarn, kError };

// fcs/event: what happened to the run, typed (fcs/events.hpp), so that recordings, the monitor and
// the live view show faults and responses as events rather than log lines.
struct EventRecord {
  EventId id = EventId::kFaultDetected;
  Severity severity = Severity::kInfo;
  std::string source;  // the service that raised it
  std::int64_t step = -1;
  double t_s = 0.0;
  int surface = -1;       // -1: not about one surface
  std::string condition;  // fdir events: the surface condition (condition_name); input and peer events: the
                          // topic or the peer; else ""
  std::string text;
};

// What a node needs from the process that hosts it: the time, a log, its own status, the rejection
// count and its loop statistics. The DDS adapter implements it over the bus; tests with a fake clock.
class NodeIo {
 public:
  virtual ~NodeIo() = default;
  virtual TimePoint now() const = 0;
  virtual void log(LogLevel level, const std::string& text) = 0;
  // The node's state as last published.
  virtual ServiceState state() const = 0;
  // Publishes the node's state on fcs/service_status.
  virtual void set_state(ServiceState state, const std::string& detail) = 0;
  // Publishes the final status and ends the process with `code` (exit_code::*).
  virtual void finish(int code, const std::string& detail) = 0;
  // Counts and logs a rejected sample.
  virtual void reject(const char* topic_name, const Verdict& verdict) = 0;
  // An output for `step` was produced for an input received at `input_received` (loop statistics).
  virtual void output(std::int64_t step, double sim_time_s, TimePoint input_received) = 0;
  // Publishes an event on fcs/event (and logs it).
  virtual void event(const EventRecord& e) = 0;
};

// The realtime gap watch of one loop input: lost once no sample came for longer than its deadline
// (after the stream started), back at the next accepted sample.
class InputWatch {
 public:
  InputWatch(const char* topic_name, std::string producer) : topic_(topic_name), producer_(std::move(producer)) {}
  void set_deadline_ms(double ms) { deadline_ms_ = ms; }
  double deadline_ms() const { return deadline_ms_; }
  // A sample was accepted at `received`: returns the gap (ms) when this ends a loss.
  std::optional<double> accepted(TimePoint received);
  // The transport signalled a missed deadline at `now`: true when this starts a loss (a sample may
  // have arrived since the miss was signalled; before the first sample there is nothing to miss).
  bool deadline_missed(TimePoint now);
  bool lost() const { return lost_; }
  bool started() const { return started_; }
  TimePoint last() const { return last_; }
  const char* topic() const { return topic_; }
  const std::string& producer() const { return producer_; }
  std::uint64_t gaps() const { return gaps_; }
  double longest_gap_ms() const { return longest_gap_ms_; }

 private:
  const char* topic_;
  std::string producer_;
  double deadline_ms_ = 0.0;
  bool started_ = false;
  bool lost_ = false;
  TimePoint last_{};
  std::uint64_t gaps_ = 0;
  double longest_gap_ms_ = 0.0;
};

}  // namespace fcs::node
