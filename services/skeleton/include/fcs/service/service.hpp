// The skeleton every FCS service process is built on (services/<name>/main.cpp only adds its loop):
//   CLI + config -> DomainParticipant (QoS profiles) -> typed, validated readers/writers -> one service
//   thread running handlers -> fcs/service_status (state, deadline misses, rejections, loop stats).
// Startup: a service reports READY once every endpoint has matched; the plant starts step 0 once all
// five are READY. End: the plant reports FINISHED, the others answer FINISHED and exit 0.
#pragma once

#include "fcs/config/services.hpp"
#include "fcs/idl/fcs.h"
#include "fcs/scenario.hpp"
#include "fcs/service/bus.hpp"
#include "fcs/service/event_queue.hpp"
#include "fcs/service/topics.hpp"
#include "fcs/service/validation.hpp"

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace fcs::service {

// Exit codes of every service and of deploy/launch.sh.
namespace exit_code {
inline constexpr int kOk = 0;
inline constexpr int kFailed = 1;     // a service failed, or a peer it depends on did
inline constexpr int kConfig = 2;     // bad command line, missing or malformed scenario / config / QoS file
inline constexpr int kStalled = 3;    // startup matching or a lockstep step timed out
inline constexpr int kPeerFailed = 4; // another service failed, stopped or went silent (it names the cause)
inline int interrupted(int signal_number) { return 128 + signal_number; }
}  // namespace exit_code

struct ServiceOptions {
  std::string scenario_path;
  std::string services_config_path;
  int domain_id = 0;
  Mode mode = Mode::kLockstep;
  std::string out_dir;  // plant only: where trace.csv and metrics.json go
  // Every loop writer also waits for fcs-record's reader before the service reports READY, so a
  // recording holds the run from step 0 (deploy/launch.sh --record passes --await-recorder).
  bool await_recorder = false;
  // The run has a hot-standby controller (deploy/launch.sh --standby-controller, realtime only): the
  // plant waits for it too and survives losing one of the two controllers; plant and guidance send
  // it every sample from step 0.
  bool standby_controller = false;
  // controller only (--standby): this instance is the hot standby, controller_standby.
  bool standby = false;
};

struct RunContext {
  ServiceOptions options;
  Scenario scenario;
  config::ServicesConfig config;
};

class Service {
 public:
  Service(std::string_view name, RunContext ctx, EventQueue& events);
  virtual ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  // Runs the service thread until the service finishes; returns its exit code.
  int run();
  // SIGINT/SIGTERM: publish STOPPED and end with 128 + signal.
  void stop_on_signal(int signal_number);

  const std::string& name() const { return name_; }

 protected:
  // --- hooks, all called on the service thread ---
  // Every endpoint of this service matched; READY has been published.
  virtual void on_ready() {}
  // Another service's status arrived. The default follows the plant: RUNNING -> RUNNING,
  // FINISHED -> answer FINISHED and exit 0, FAILED/STOPPED -> exit 4.
  virtual void on_peer_status(const msg::ServiceStatus& status);
  // Another service's status writer lost liveliness before it finished. Default: fail if it is the plant.
  virtual void on_peer_silent(const std::string& service);
  // Realtime (docs/RESILIENCE.md): a loop input that had started missed its deadline -- no sample for
  // longer than the topic's deadline period -- (lost), or its first sample after that arrived (back,
  // gap_ms after the last one). The skeleton has logged it naming the producer; both run before the
  // sample's own handler (back) or on the service thread (lost).
  virtual void on_input_lost(const char* /*topic_name*/) {}
  virtual void on_input_back(const char* /*topic_name*/, double /*gap_ms*/) {}
  // When on_wakeup() should run next (none: only events drive the service).
  virtual std::optional<Clock::time_point> next_wakeup() const { return std::nullopt; }
  virtual void on_wakeup(Clock::time_point /*now*/) {}

  // --- helpers ---
  // A loop-topic reader: each sample is writer-checked (check_writer), value-checked (check_values)
  // and step-checked (gate);
  // rejected ones are counted and logged, accepted ones are marked in the gate and handed on.
  template <class T>
  Reader<T>& subscribe_loop(const char* topic_name, StepGate& gate, std::function<void(const T&, const SampleMeta&)> on_accepted);
  // ownership_strength: fcs/virtual_command only (EXCLUSIVE ownership), config controller.ownership_strength_*.
  template <class T>
  Writer<T>& publish_loop(const char* topic_name, std::uint32_t ownership_strength = 0) {
    std::vector<std::string> readers = loop_topic_readers(topic_name, mode_, ctx_.options.standby_controller);
    if (ctx_.options.await_recorder) readers.emplace_back(name::kRecorder);
    return bus_.writer<T>(topic_name, profile::loop_writer(topic_name, mode_), std::move(readers), ownership_strength);
  }
  // Counts and logs a rejected sample (also for checks a service makes itself).
  void reject(const char* topic_name, const Verdict& verdict);
  // Loop statistics: an output for `step` was written for an input received at `input_received`.
  void record_output(std::int64_t step, double sim_time_s, Clock::time_point input_received);

  void set_state(msg::ServiceState state, const std::string& detail);
  msg::ServiceState state() const { return state_; }
  // Publishes the final status (FINISHED for kOk, FAILED otherwise), waits for it to be
  // acknowledged, and ends the service thread with `code`.
  void finish(int code, const std::string& detail);
  const std::map<std::string, msg::ServiceStatus>& peers() const { return peers_; }
  const RejectionCounters& rejections() const { return rejections_; }
  std::uint64_t deadline_misses() const { return bus_.requested_deadline_misses() + bus_.offered_deadline_misses(); }
  // The scenario's step count and dt, as gates need them.
  StepGate make_gate() const { return StepGate(scenario_.steps(), scenario_.step_s, mode_ == Mode::kLockstep); }
  bool ready() const { return ready_; }
  // Realtime: this loop input is lost (its deadline missed, no sample since).
  bool input_lost(const char* topic_name) const;

  const std::string name_;
  const RunContext ctx_;
  const Scenario& scenario_;
  const config::ServicesConfig& config_;
  const Mode mode_;
  EventQueue& events_;
  Bus bus_;

 private:
  void publish_status();
  void check_ready();
  // READY, and the plant RUNNING: RUNNING too (at step 0, or at the current step after a restart).
  void join_loop(const msg::ServiceStatus& plant);
  void on_status_sample(const msg::ServiceStatus& s, const SampleMeta& meta);
  // Status samples whose writer's participant is not discovered yet (its name decides whether the
  // sample is believed): handled again when a participant is discovered.
  std::vector<std::pair<msg::ServiceStatus, SampleMeta>> undiscovered_status_;
  void retry_undiscovered_status();
  void on_status_liveliness(const InstanceHandle& handle, bool alive);
  void confirm_silences(Clock::time_point now);
  std::map<std::string, Clock::time_point> silence_suspects_;  // lease lapsed -> when to confirm it
  // The loop inputs' gap watch (realtime): one per subscribe_loop.
  struct InputWatch {
    const char* topic;
    std::string producer;
    double deadline_ms = 0.0;
    bool started = false;  // a sample was accepted (no gap is reported before the stream starts)
    bool lost = false;
    Clock::time_point last;  // the last accepted sample
    std::uint64_t gaps = 0;
    double longest_gap_ms = 0.0;
  };
  std::size_t add_input_watch(const char* topic_name);
  void set_input_deadline(std::size_t watch, double deadline_s);
  void input_accepted(std::size_t watch, Clock::time_point received);
  void input_deadline_missed(std::size_t watch);
  std::string input_gap_summary() const;
  std::vector<InputWatch> inputs_;

  // Held by whichever thread runs a handler: the service thread (events, wake-ups) or a listener
  // thread (loop samples). Every member of a service is touched only under it.
  std::mutex mutex_;
  bool running_ = false;  // run() has started: inline handlers may run

  Writer<msg::ServiceStatus>* status_writer_ = nullptr;
  msg::ServiceState state_ = msg::SERVICE_STARTING;
  std::string detail_;
  bool ready_ = false;
  bool done_ = false;
  int exit_code_ = exit_code::kOk;
  Clock::time_point started_;
  Clock::time_point next_status_;

  std::map<std::string, msg::ServiceStatus> peers_;
  std::vector<std::pair<InstanceHandle, std::string>> status_writers_;  // liveliness handle -> service

  RejectionCounters rejections_;
  std::uint64_t malformed_seen_ = 0;  // malformed_payloads() already counted in rejections_
  std::map<std::pair<std::string, int>, std::uint64_t> rejections_by_topic_;
  std::uint64_t steps_processed_ = 0;
  std::int64_t last_step_ = -1;
  double last_sim_time_s_ = 0.0;
  double processing_sum_us_ = 0.0;
  double processing_max_us_ = 0.0;
};

template <class T>
Reader<T>& Service::subscribe_loop(const char* topic_name, StepGate& gate,
                                   std::function<void(const T&, const SampleMeta&)> on_accepted) {
  // Lockstep handles every sample; realtime only the newest of those that arrived together.
  const std::size_t watch = add_input_watch(topic_name);
  Reader<T>& reader = bus_.reader<T>(topic_name, profile::loop_reader(topic_name, mode_), {std::string(loop_topic_producer(topic_name))},
                        mode_ == Mode::kLockstep ? Dispatch::kInline : Dispatch::kInlineNewest,
                        [this, topic_name, &gate, watch, on_accepted = std::move(on_accepted)](const T& s, const SampleMeta& meta) {
                          // A second publisher on the topic first (SPEC §9): its samples are not the loop's.
                          if (auto v = check_writer(topic_name, bus_.participant_of(meta.publication_handle))) {
                            return reject(topic_name, *v);
                          }
                          if (auto v = check_values(s, config_.limits)) return reject(topic_name, *v);
                          if (auto v = gate.check(s.step(), s.sim_time_s())) return reject(topic_name, *v);
                          gate.accept(s.step());
                          input_accepted(watch, meta.received);
                          on_accepted(s, meta);
                        });
  // Realtime loop profiles carry a deadline (lockstep ones none: the plant's step timeout covers stalls).
  set_input_deadline(watch, reader.deadline_s());
  if (mode_ == Mode::kRealtime) reader.on_deadline_missed([this, watch] { input_deadline_missed(watch); });
  return reader;
}

// The common main(): parses `--scenario FILE [--domain N] [--mode lockstep|realtime]
// [--services-config FILE] [--check]` (plus `--out DIR` when with_out_dir), loads the scenario and
// services config (exit 2 with the reason when either is missing or malformed), sets up logging,
// signals and the QoS profiles, builds the service with make_service and runs it.
using ServiceFactory = std::function<std::unique_ptr<Service>(RunContext ctx, EventQueue& events)>;
struct ServiceInfo {
  std::string_view name;         // status key, e.g. "actuator_bank"
  std::string_view binary;       // e.g. "fcs-actuator-bank"
  std::string_view description;  // one line for --help
  bool with_out_dir = false;
  bool with_standby = false;     // controller: --standby
};
int service_main(int argc, char** argv, const ServiceInfo& info, const ServiceFactory& make_service);

// "FINISHED" etc.
const char* state_name(msg::ServiceState s);

}  // namespace fcs::service
