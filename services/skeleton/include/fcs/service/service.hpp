// The process around a node (services/<name>/main.cpp adds only the wiring):
//   CLI + config (service_main.cpp) -> DomainParticipant with typed, validated readers and writers
//   (bus.hpp) -> one service thread running events (event_queue.hpp) -> lifecycle and fcs/service_status
//   (this class) -> the other services' statuses (peer_watch.hpp). The node itself has no DDS.
// Startup: a service reports READY once every endpoint has matched; the plant starts step 0 once all
// five are READY. End: the plant reports FINISHED, the others answer FINISHED and exit 0.
#pragma once

#include "fcs/config/services.hpp"
#include "fcs/idl/fcs.h"
#include "fcs/node/loop_node.hpp"
#include "fcs/scenario.hpp"
#include "fcs/service/bus.hpp"
#include "fcs/service/event_queue.hpp"
#include "fcs/service/participant.hpp"
#include "fcs/service/peer_watch.hpp"
#include "fcs/service/topics.hpp"
#include "fcs/service/validation.hpp"

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>

namespace fcs::service {

namespace exit_code = node::exit_code;

struct ServiceOptions {
  std::string scenario_path;
  std::string services_config_path;
  int domain_id = 0;
  Mode mode = Mode::kLockstep;
  std::string out_dir;  // plant only: where trace.csv and metrics.json go
  // Every loop writer also waits for fcs-record's reader before READY, so a recording holds the run
  // from step 0 (deploy/launch.sh --record passes --await-recorder).
  bool await_recorder = false;
  // The run has a hot-standby controller (realtime only): the plant waits for it too and survives
  // losing one of the two controllers; plant and guidance send it every sample from step 0.
  bool standby_controller = false;
  bool standby = false;  // controller only (--standby): this instance is the hot standby
  // Network options, run identity and keystore (name, domain and role are the service's).
  ParticipantOptions participant;
};

struct RunContext {
  ServiceOptions options;
  Scenario scenario;
  config::ServicesConfig config;
};

// The nodes' settings from config/services.yaml and the command line.
node::NodeSettings node_settings(const RunContext& ctx);

class Service : public node::NodeIo {
 public:
  Service(std::string_view name, RunContext ctx, EventQueue& events);
  ~Service() override;
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  // Runs the service thread until the service finishes; returns its exit code.
  int run();
  // SIGINT/SIGTERM: publish STOPPED and end with 128 + signal.
  void stop_on_signal(int signal_number);
  const std::string& name() const { return name_; }

  // --- node::NodeIo ---
  node::TimePoint now() const override { return Clock::now(); }
  void log(node::LogLevel level, const std::string& text) override;
  node::ServiceState state() const override { return state_; }
  void set_state(node::ServiceState state, const std::string& detail) override;
  // Publishes the final status (FINISHED for kOk, FAILED otherwise), waits for it to be
  // acknowledged, and ends the service thread with `code`.
  void finish(int code, const std::string& detail) override;
  void reject(const char* topic_name, const Verdict& verdict) override;
  void output(std::int64_t step, double sim_time_s, node::TimePoint input_received) override;
  void event(const node::EventRecord& e) override;

 protected:
  // --- hooks, all called on the service thread ---
  // Every endpoint of this service matched; READY has been published.
  virtual void on_ready() {}
  // Another service's (vetted) status arrived. The default follows the plant: RUNNING -> RUNNING,
  // FINISHED -> answer FINISHED and exit 0, FAILED/STOPPED -> exit 4.
  virtual void on_peer_status(const msg::ServiceStatus& status);
  // Another service's status writer lost liveliness before it finished. Default: fail if it is the plant.
  virtual void on_peer_silent(const std::string& service);
  // When on_wakeup() should run next (none: only events drive the service).
  virtual std::optional<Clock::time_point> next_wakeup() const { return std::nullopt; }
  virtual void on_wakeup(Clock::time_point /*now*/) {}

  // The node whose loop inputs this service's readers feed (deadline misses, gap summary).
  void attach(node::LoopNode& n) { node_ = &n; }
  // A loop-topic reader: each sample is writer-checked (check_writer) and value-checked
  // (check_values); rejected ones are counted and logged, the others handed to on_sample, which gives
  // them to the node (the node's StepGate checks the step). Realtime deadline misses go to the node.
  template <class T>
  Reader<T>& subscribe_loop(const char* topic_name, std::function<void(const T&, const SampleMeta&)> on_sample);
  // ownership_strength: fcs/virtual_command only (EXCLUSIVE ownership), config controller.ownership_strength_*.
  template <class T>
  Writer<T>& publish_loop(const char* topic_name, std::uint32_t ownership_strength = 0) {
    std::vector<std::string> readers =
        loop_topic_readers(topic_name, mode_, node::run_shape(scenario_, ctx_.options.standby_controller));
    if (ctx_.options.await_recorder) readers.emplace_back(name::kRecorder);
    return bus_.writer<T>(topic_name, profile::loop_writer(topic_name, mode_), std::move(readers), ownership_strength);
  }
  template <class T>
  void write(Writer<T>& writer, const T& sample, const char* topic_name, std::int64_t step) {
    if (!writer.write(sample)) spdlog_write_failed(topic_name, step);
  }

  const std::map<std::string, msg::ServiceStatus>& peers() const { return peer_watch_.peers(); }
  // Participants of other runs this service saw and ignored.
  std::size_t foreign_participants_ignored() const { return foreign_seen_.size(); }
  const RejectionCounters& rejections() const { return rejections_; }
  std::uint64_t deadline_misses() const { return bus_.requested_deadline_misses() + bus_.offered_deadline_misses(); }
  bool ready() const { return ready_; }
  bool done() const { return done_; }

  const std::string name_;
  const RunContext ctx_;
  const Scenario& scenario_;
  const config::ServicesConfig& config_;
  const Mode mode_;
  EventQueue& events_;
  Bus bus_;

 private:
  void spdlog_write_failed(const char* topic_name, std::int64_t step) const;
  void publish_status();
  void check_ready();
  // READY, and the plant RUNNING: RUNNING too (at step 0, or at the current step after a restart).
  void join_loop(const msg::ServiceStatus& plant);
  void on_status_sample(const msg::ServiceStatus& s, const SampleMeta& meta);
  void handle_peer_status(const msg::ServiceStatus& s);
  void confirm_silences(Clock::time_point now);
  // Another loop's services on the domain: refuse to start if it was there first, else ignore them.
  void check_other_runs();
  Clock::time_point next_wake(Clock::time_point match_deadline) const;

  // Held by whichever thread runs a handler: the service thread (events, wake-ups) or a listener
  // thread (loop samples). Every member of a service is touched only under it.
  std::mutex mutex_;
  bool running_ = false;  // run() has started: inline handlers may run

  node::LoopNode* node_ = nullptr;
  PeerWatch peer_watch_;
  Writer<msg::ServiceStatus>* status_writer_ = nullptr;
  Writer<msg::Event>* event_writer_ = nullptr;
  std::uint64_t events_sent_ = 0;
  std::set<std::string> silent_peers_;  // confirmed silent (peer_lost raised), until their status returns
  node::ServiceState state_ = node::ServiceState::kStarting;
  std::string detail_;
  bool ready_ = false;
  bool done_ = false;
  int exit_code_ = exit_code::kOk;
  Clock::time_point started_;
  Clock::time_point next_status_;

  RejectionCounters rejections_;
  std::map<std::string, RemoteIdentity> foreign_seen_;  // other runs' services, by run + name + host
  std::uint64_t malformed_seen_ = 0;                    // malformed_payloads() already counted in rejections_
  std::map<std::pair<std::string, int>, std::uint64_t> rejections_by_topic_;
  std::uint64_t steps_processed_ = 0;
  std::int64_t last_step_ = -1;
  double last_sim_time_s_ = 0.0;
  double processing_sum_us_ = 0.0;
  double processing_max_us_ = 0.0;
};

template <class T>
Reader<T>& Service::subscribe_loop(const char* topic_name, std::function<void(const T&, const SampleMeta&)> on_sample) {
  // Lockstep handles every sample; realtime only the newest of those that arrived together.
  Reader<T>& reader = bus_.reader<T>(
      topic_name, profile::loop_reader(topic_name, mode_), {std::string(loop_topic_producer(topic_name))},
      mode_ == Mode::kLockstep ? Dispatch::kInline : Dispatch::kInlineNewest,
      [this, topic_name, on_sample = std::move(on_sample)](const T& s, const SampleMeta& meta) {
        // A second publisher on the topic first (SPEC §9): its samples are not the loop's.
        if (auto v = check_writer(topic_name, bus_.participant_of(meta.publication_handle))) {
          return reject(topic_name, *v);
        }
        if (auto v = check_values(s, config_.limits)) return reject(topic_name, *v);
        on_sample(s, meta);
      });
  // Realtime loop profiles carry a deadline (lockstep ones none: the plant's step timeout covers stalls).
  if (node_ != nullptr) node_->set_input_deadline_ms(topic_name, reader.deadline_s() * 1e3);
  if (mode_ == Mode::kRealtime) {
    reader.on_deadline_missed([this, topic_name] {
      if (!done_ && node_ != nullptr) node_->input_deadline_missed(topic_name);
    });
  }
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
  bool with_standby = false;  // controller: --standby
};
int service_main(int argc, char** argv, const ServiceInfo& info, const ServiceFactory& make_service);

// "FINISHED" etc.
const char* state_name(msg::ServiceState s);
// The node's state as the IDL enumerates it (same order), and back.
inline msg::ServiceState to_msg(node::ServiceState s) { return static_cast<msg::ServiceState>(static_cast<int>(s)); }
inline node::ServiceState node_state(msg::ServiceState s) {
  return static_cast<node::ServiceState>(static_cast<int>(s));
}
// A peer's status as the plant node needs it.
node::PeerStatus peer_status_of(const msg::ServiceStatus& s);

}  // namespace fcs::service
