// plant: gamma_k -> Plant::step (RK4, eq. 45-49) -> x_{k+1}; and the run's conductor:
//   start gate: step 0 once every service (and the hot standby, when the run has one) is READY;
//   lockstep: step k ends with gamma_k, a step longer than lockstep_step_timeout_ms is a stall that
//   names the service holding up the chain; realtime: ticks at run start + k dt with the latest gamma;
//   end: FINISHED, the others' answers, then the run's report (metrics, loop latency).
// Realtime (docs/RESILIENCE.md): the loop survives the loss of any other service and takes it back.
#pragma once

#include "fcs/metrics.hpp"
#include "fcs/model.hpp"
#include "fcs/node/loop_node.hpp"
#include "fcs/node/quantiles.hpp"
#include "fcs/node/samples.hpp"
#include "fcs/trace.hpp"

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fcs::node {

// What the plant knows at the end of the run, for metrics.json.
struct RunReport {
  RunMetrics metrics;                     // deadline_misses: the other services' (the adapter adds its own)
  std::map<std::string, double> extra;    // realtime: loop latency, tick jitter, steps without surface state
  std::vector<std::string> peer_reports;  // each service's final counters, one line each
};

class PlantNode final : public LoopNode {
 public:
  PlantNode(const Scenario& scenario, Mode mode, const NodeSettings& settings, NodeIo& io);
  // x_k to publish; its publish_time_ns is the node clock's when it is published (the loop latency is
  // measured from it).
  std::function<void(const bus::AircraftState&)> publish_state;
  std::function<void(const TraceRow&)> write_row;
  std::function<void(const RunReport&)> write_report;
  // Realtime: each loop latency as it is measured (loop_latency.csv), so that none is kept in memory.
  std::function<void(std::int64_t step, double latency_us)> write_latency;
  // The transport's account of endpoints not matched yet (for the start gate's timeout message).
  std::function<std::string()> describe_unmatched;

  // This plant's own endpoints matched (READY).
  void on_ready();
  void on_peer_status(const std::string& who, const PeerStatus& status);
  void on_peer_silent(const std::string& who);
  void on_surface_state(const bus::SurfaceState& g, TimePoint received);
  // An event of the run: the FDIR's detections go into metrics.json.
  void on_event(const EventRecord& e);
  void on_event(const bus::Event& e);  // checked (check_event) first: a bad one is rejected
  // A surface's fault as the actuator bank reports it (fcs/surface_health): faults injected during the
  // run (fcs-fault) are known to metrics.json `fdir` from these, the scenario's from the scenario.
  void on_surface_fault(int surface, std::int64_t step, const std::optional<FaultType>& fault);
  void on_surface_health(const bus::SurfaceHealth& h);
  std::optional<TimePoint> next_wakeup() const;
  void on_wakeup(TimePoint now);

  std::int64_t current_step() const { return k_; }
  const Plant& plant() const { return plant_; }
  // The services lost mid-run and not back (realtime), with the step they were lost at.
  const std::map<std::string, std::int64_t>& lost() const { return lost_; }

 private:
  enum class Phase { kWaitingForServices, kRunning, kCollectingAnswers };
  std::vector<std::string_view> services() const;
  bool covered_by_twin(const std::string& who) const;
  void maybe_start();
  std::string services_not_ready() const;
  void publish_state_now(TimePoint now);
  void complete_step(TimePoint now);
  TimePoint tick_time(std::int64_t k) const;
  std::string waiting_for() const;
  void stall();
  void end_run();
  void on_peer_status_running(const std::string& who, ServiceState st, const PeerStatus& s);
  void lose(const std::string& who, const std::string& why);
  std::string lost_names() const;
  void maybe_end_with_metrics();
  void end_with_metrics();
  RunReport make_report() const;

  Plant plant_;
  MetricsAccumulator metrics_;
  const std::int64_t steps_;
  Input& surface_state_;
  std::map<std::string, PeerStatus> peers_;
  bool ready_ = false;
  Phase phase_ = Phase::kWaitingForServices;
  TimePoint created_;
  TimePoint run_started_{};
  TimePoint step_started_{};
  TimePoint answers_deadline_{};
  TimePoint last_input_received_{};
  std::int64_t k_ = 0;
  TraceRow row_;
  Lineage latest_lineage_;  // realtime: of the latest surface state
  SurfaceVector latest_gamma_ = SurfaceVector::Zero();
  // Run-long figures in fixed memory: the publish times of the last latency_window_steps steps (by
  // step modulo the window), the steps answered, and the distributions.
  std::vector<std::pair<std::int64_t, TimePoint>> published_;
  std::int64_t answered_ = 0;
  std::int64_t latency_unmeasured_ = 0;  // surface states of steps older than the window
  StreamingQuantiles latency_us_;
  StreamingQuantiles tick_lateness_us_;  // realtime: wake-up time - scheduled tick time (us)
  std::int64_t tick_overruns_ = 0;
  std::map<std::string, std::int64_t> lost_;
  std::vector<FdirDetectionRecord> detections_;
  std::vector<InjectedFault> reported_faults_;  // from surface_health, in the order they took effect
};

}  // namespace fcs::node
