// The base of every service node: its loop inputs (each step-gated and, in realtime, watched for
// gaps) and the settings the services share. A node acts only on what it is handed: samples with
// the time they were received, deadline misses signalled by the transport, and the NodeIo port.
#pragma once

#include "fcs/node/node.hpp"
#include "fcs/node/parameters.hpp"
#include "fcs/node/ports.hpp"
#include "fcs/scenario.hpp"

#include <deque>
#include <memory>
#include <string>

namespace fcs::node {

// The timing choices the nodes take from config/services.yaml: filled from there only
// (fcs/config/node_settings.hpp), so that no default here can differ from the shipped file.
struct NodeSettings {
  double match_timeout_s = 0.0;              // plant: every service READY within this
  double lockstep_step_timeout_ms = 0.0;     // plant, lockstep: a step that takes longer is a stall
  double finish_timeout_ms = 0.0;            // plant: how long to wait for the FINISHED answers
  double failsafe_hold_ms = 0.0;             // actuator_bank: hold the last command this long, then slew
  double surface_state_hold_after_ms = 0.0;  // allocator, realtime: surface_state missing this long -> hold
  int input_gap_log_limit = 0;               // per input: gaps logged one by one, the rest counted
  int input_gap_event_limit = 0;             // per input: the first gaps raised as events (input_lost/returned)
  int weight_log_period_steps = 0;           // controller: log ||W_hat|| and v every this many steps
  double quantile_relative_error = 0.0;      // run-long statistics: quantiles within this fraction
  int latency_window_steps = 0;              // plant: publish times kept this many steps for the latency
  bool standby_controller = false;           // the run has a hot-standby controller (the command line's)
};

// Which optional readers the run of `scenario` has.
bus::RunShape run_shape(const Scenario& scenario, bool standby_controller);

class LoopNode {
 public:
  LoopNode(std::string name, const Scenario& scenario, Mode mode, const NodeSettings& settings, NodeIo& io);
  virtual ~LoopNode() = default;
  LoopNode(const LoopNode&) = delete;
  LoopNode& operator=(const LoopNode&) = delete;

  const std::string& name() const { return name_; }
  Mode mode() const { return mode_; }
  const NodeSettings& settings() const { return settings_; }
  // What the node reads and writes on the bus (the service skeleton wires them).
  const Ports& ports() const { return ports_; }
  // The transport's deadline (ms) of a loop input's reader: a gap longer than it is a loss.
  void set_input_deadline_ms(const char* topic_name, double ms);
  // The transport signalled a missed deadline on a loop input (realtime).
  void input_deadline_missed(const char* topic_name);
  bool input_lost(const char* topic_name) const;
  // "fcs/surface_command 2 (longest 63.0 ms), ..." for the exit log.
  std::string input_gap_summary() const;
  // The node's run-time parameters, when its service reads fcs/parameter_request (else null).
  Tunables* parameters() { return tunables_.get(); }

 protected:
  struct Input {
    const char* topic;
    StepGate gate;
    InputWatch watch;
  };
  Input& add_input(const char* topic_name);
  // Gate and watch: true when the sample of `step` at `t_s` is to be applied (else rejected via io).
  bool admit(Input& input, std::int64_t step, double t_s, TimePoint received);
  // Realtime gap watch: an input lost (its deadline missed), or back after gap_ms.
  virtual void on_input_lost(const char* /*topic_name*/) {}
  virtual void on_input_back(const char* /*topic_name*/, double /*gap_ms*/) {}
  bool lockstep() const { return mode_ == Mode::kLockstep; }
  // Publishes an event of this node at `step` (surface -1: none; condition: the FDIR's, else "").
  void raise(EventId id, Severity severity, std::int64_t step, int surface, std::string text,
             std::string condition = "");
  // dt of a stage answering step k whose last answer was for step `last` (-1: none): lockstep always
  // dt; realtime spans every step since the last answer.
  double span_dt(std::int64_t k, std::int64_t last) const;
  // The service reads fcs/parameter_request: its ports declared, its scenario's changes scheduled.
  Tunables& enable_parameters();

  const std::string name_;
  const Scenario scenario_;
  const Mode mode_;
  const NodeSettings settings_;
  NodeIo& io_;
  Ports ports_;

 private:
  Input* find(const char* topic_name);
  const Input* find(const char* topic_name) const;
  std::deque<Input> inputs_;
  std::unique_ptr<Tunables> tunables_;
};

}  // namespace fcs::node
