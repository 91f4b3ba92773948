// The process around a node (services/<name>/main.cpp adds only the wiring):
//   CLI + config (service_main.cpp) -> DomainParticipant with typed, validated readers and writers
//   (bus.hpp) -> one service thread running events (event_queue.hpp) -> lifecycle and fcs/service_status
//   (this class) -> the other services' statuses (peer_watch.hpp). The node itself has no DDS.
// Startup: a service reports READY once every endpoint has matched; the plant starts step 0 once all
// five are READY. End: the plant reports FINISHED, the others answer FINISHED and exit 0.
#pragma once

#include "fcs/config/services.hpp"
#include "fcs/dds/bus.hpp"
#include "fcs/dds/event_queue.hpp"
#include "fcs/dds/participant.hpp"
#include "fcs/dds/topics.hpp"
#include "fcs/node/loop_node.hpp"
#include "fcs/node/ports.hpp"
#include "fcs/scenario.hpp"
#include "fcs/service/peer_watch.hpp"
#include "fcs/service/status.hpp"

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
// The DDS runtime and the bus's vocabulary, as the skeleton uses them.
using bus::Mode;
using bus::mode_name;
using bus::Rejection;
using bus::RejectionCounters;
using bus::Verdict;
using dds::Bus;
using dds::Clock;
using dds::Dispatch;
using dds::EventQueue;
using dds::InstanceHandle;
using dds::ParticipantOptions;
using dds::Reader;
using dds::RemoteIdentity;
using dds::SampleMeta;
using dds::Writer;
namespace name = bus::name;
namespace profile = dds::profile;
namespace topic = bus::topic;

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
  virtual void on_peer_status(const bus::ServiceStatus& status);
  // Another service's status writer lost liveliness before it finished. Default: fail if it is the plant.
  virtual void on_peer_silent(const std::string& service);
  // When on_wakeup() should run next (none: only events drive the service).
  virtual std::optional<Clock::time_point> next_wakeup() const { return std::nullopt; }
  virtual void on_wakeup(Clock::time_point /*now*/) {}

  // Connects the node: each of its input ports to a reader and each output port to a writer of the bus
  // table's endpoints of this service in this run (the topics it produces, those it reads in this
  // mode and run shape), with the table's QoS profiles. Every sample read passes the transport's
  // checks first (a loop topic's writer, check_writer; every value, bus::check_values) and is counted
  // and logged when rejected; loop samples are handled on the listener thread, the others on the
  // service thread. Throws std::logic_error when the node's ports and the table disagree.
  void attach(node::LoopNode& n);

  const std::map<std::string, bus::ServiceStatus>& peers() const { return peer_watch_.peers(); }
  // Participants of other runs this service saw and ignored.
  std::size_t foreign_participants_ignored() const { return isolation_.ignored(); }
  const RejectionCounters& rejections() const { return rejections_; }
  std::uint64_t deadline_misses() const { return bus_.requested_deadline_misses() + bus_.offered_deadline_misses(); }
  bool ready() const { return ready_; }
  bool done() const { return done_; }

  const std::string name_;
  const RunContext ctx_;
  const Scenario& scenario_;
  const config::ServicesConfig& config_;
  const node::NodeSettings settings_;  // the node's, from config/services.yaml and the command line
  const Mode mode_;
  EventQueue& events_;
  Bus bus_;

 private:
  void spdlog_write_failed(const char* topic_name, std::int64_t step) const;
  template <class T>
  void subscribe(const bus::TopicInfo& t, const node::Ports::Input& in);
  template <class T>
  void publish(const bus::TopicInfo& t, std::vector<std::string> readers);
  void publish_status();
  void check_ready();
  // READY, and the plant RUNNING: RUNNING too (at step 0, or at the current step after a restart).
  void join_loop(const bus::ServiceStatus& plant);
  void on_status_sample(const bus::ServiceStatus& s, const SampleMeta& meta);
  void handle_peer_status(const bus::ServiceStatus& s);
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
  Writer<bus::ServiceStatus>* status_writer_ = nullptr;
  Writer<bus::Event>* event_writer_ = nullptr;
  bus::SampleLimits limits_;  // config/services.yaml sample_limits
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
  RunIsolation isolation_;
  std::uint64_t malformed_seen_ = 0;  // malformed_payloads() already counted in rejections_
  std::map<std::pair<std::string, int>, std::uint64_t> rejections_by_topic_;
  LoopCounters loop_;
};

// A service that is its node and nothing more: the node built from the run, its ports wired.
template <class Node>
class NodeService final : public Service {
 public:
  NodeService(std::string_view name, RunContext ctx, EventQueue& events)
      : Service(name, std::move(ctx), events), node_(scenario_, mode_, settings_, *this) {
    attach(node_);
  }

 private:
  Node node_;
};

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
const char* state_name(bus::ServiceState s);

}  // namespace fcs::service
