#include "fcs/node/plant.hpp"

#include "fcs/components.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace fcs::node {

namespace {

struct LatencySummary {
  double p50_us = 0.0, p99_us = 0.0, max_us = 0.0;
  std::uint64_t samples = 0;
};

// Nearest-rank percentiles (within the histogram's relative error) and the exact maximum.
LatencySummary summarize(const StreamingQuantiles& us) {
  LatencySummary s;
  s.samples = us.count();
  if (s.samples == 0) return s;
  s.p50_us = us.quantile(50.0);
  s.p99_us = us.quantile(99.0);
  s.max_us = us.max();
  return s;
}

// The histograms' range in microseconds: from the steady clock's nanosecond to 10^12 us (11.6 days).
constexpr double kSmallestUs = 1e-3;
constexpr double kLargestUs = 1e12;

bool working(ServiceState st) {
  return st == ServiceState::kReady || st == ServiceState::kRunning || st == ServiceState::kFailsafe;
}

}  // namespace

PlantNode::PlantNode(const Scenario& scenario, Mode mode, const NodeSettings& settings, NodeIo& io)
    : LoopNode(std::string(name::kPlant), scenario, mode, settings, io),
      plant_(scenario.aircraft, scenario.initial_state),
      metrics_(scenario.aircraft.effectiveness(), scenario.aircraft.limits),
      steps_(scenario.steps()),
      surface_state_(add_input(topic::kSurfaceState)),
      created_(io.now()),
      published_(static_cast<std::size_t>(settings.latency_window_steps), {-1, TimePoint{}}),
      latency_us_(settings.quantile_relative_error, kSmallestUs, kLargestUs),
      tick_lateness_us_(settings.quantile_relative_error, kSmallestUs, kLargestUs) {
  // Until the first surface state arrives (realtime), the surfaces are where the bank starts.
  latest_gamma_ = make_actuator_bank(scenario).output();
  // No answer can exist for a state not yet published.
  surface_state_.gate.set_ceiling(-1);
  ports_.input<bus::SurfaceState>(topic::kSurfaceState,
                                  [this](const bus::SurfaceState& g, TimePoint t) { on_surface_state(g, t); });
  // The FDIR's detections, and the faults the bank reports, for metrics.json `fdir`.
  if (scenario.fdir.enabled()) {
    ports_.input<bus::Event>(topic::kEvent, [this](const bus::Event& e, TimePoint) { on_event(e); });
    ports_.input<bus::SurfaceHealth>(topic::kSurfaceHealth,
                                     [this](const bus::SurfaceHealth& h, TimePoint) { on_surface_health(h); });
  }
  ports_.output(topic::kAircraftState, publish_state);
  // The plant answers the parameter requests no other service owns (the model, the step): refused.
  enable_parameters();
}

// The services the plant conducts: the five, and the hot standby when the run has one (it must be
// READY before step 0 so that it sees every sample).
std::vector<std::string_view> PlantNode::services() const {
  std::vector<std::string_view> v(kServiceNames.begin(), kServiceNames.end());
  if (settings_.standby_controller) v.push_back(name::kControllerStandby);
  if (scenario_.fdir.enabled()) v.push_back(name::kFdir);
  return v;
}

void PlantNode::on_surface_fault(int surface, std::int64_t step, const std::optional<FaultType>& fault) {
  if (surface < 0 || surface >= kSurfaces || step < 0) return;
  InjectedFault* open = nullptr;
  for (InjectedFault& f : reported_faults_)
    if (f.surface == surface && f.end_step < 0) open = &f;
  const std::string type = fault ? fault_type_name(*fault) : "";
  if (open != nullptr && open->type == type) return;  // the same fault again (another health report)
  if (open != nullptr) open->end_step = step;
  if (fault) reported_faults_.push_back({surface, type, step, -1});
}

void PlantNode::on_surface_health(const bus::SurfaceHealth& h) {
  on_surface_fault(surface_index(h.surface), h.step, fault_type_of(h.active_fault));
}

void PlantNode::on_event(const bus::Event& e) {
  if (auto v = check_event(e)) return io_.reject(topic::kEvent, *v);
  on_event(event_of(e));
}

void PlantNode::on_event(const EventRecord& e) {
  if (e.id != EventId::kFaultDetected || e.source != name::kFdir || e.surface < 0) return;
  FdirDetectionRecord d;
  d.surface = e.surface;
  d.detection_step = e.step;
  d.condition = e.condition;
  detections_.push_back(d);
}

// A lost controller instance whose twin is still in the loop: the run does not miss it (EXCLUSIVE
// ownership of fcs/virtual_command hands the readers the twin's commands).
bool PlantNode::covered_by_twin(const std::string& who) const {
  if (!settings_.standby_controller) return false;
  const std::string_view twin = who == name::kController          ? name::kControllerStandby
                                : who == name::kControllerStandby ? name::kController
                                                                  : std::string_view();
  return !twin.empty() && lost_.count(std::string(twin)) == 0;
}

void PlantNode::on_ready() {
  ready_ = true;
  maybe_start();
}

void PlantNode::maybe_start() {
  if (phase_ != Phase::kWaitingForServices || !ready_) return;
  for (std::string_view s : services()) {
    if (s == name::kPlant) continue;
    const auto it = peers_.find(std::string(s));
    if (it == peers_.end()) return;
    if (it->second.state != ServiceState::kReady && it->second.state != ServiceState::kRunning) return;
  }
  phase_ = Phase::kRunning;
  run_started_ = io_.now();
  const double waited_s = std::chrono::duration<double>(run_started_ - created_).count();
  io_.log(LogLevel::kInfo,
          fmt::format("plant: all five services READY{}{} after {:.3f} s; starting step 0 of {} ({})",
                      settings_.standby_controller ? " (and the hot standby controller_standby)" : "",
                      scenario_.fdir.enabled() ? " (and fdir)" : "", waited_s, steps_, mode_name(mode_)));
  io_.set_state(ServiceState::kRunning, "running " + std::string(mode_name(mode_)));
  publish_state_now(run_started_);
}

std::string PlantNode::services_not_ready() const {
  std::string s;
  for (std::string_view n : services()) {
    if (n == name::kPlant) continue;
    const auto it = peers_.find(std::string(n));
    const std::string st = it == peers_.end() ? "not seen" : state_name(it->second.state);
    if (st == "READY" || st == "RUNNING") continue;
    s += (s.empty() ? "" : ", ") + std::string(n) + " (" + st + ")";
  }
  return s;
}

void PlantNode::publish_state_now(TimePoint now) {
  const double t_s = step_time(k_, scenario_.step_s);
  row_ = TraceRow{};
  row_.step = k_;
  row_.t_s = t_s;
  row_.x = plant_.state();
  step_started_ = now;
  surface_state_.gate.set_ceiling(k_);
  published_[static_cast<std::size_t>(k_) % published_.size()] = {k_, now};
  bus::AircraftState x = state_sample(k_, t_s, row_.x);
  x.publish_time_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch()).count();
  publish_state(x);
}

void PlantNode::on_surface_state(const bus::SurfaceState& g, TimePoint received) {
  if (!admit(surface_state_, g.step, g.sim_time_s, received)) return;
  // Loop latency: state published -> the surface state of that step received (admitted steps only
  // rise, so each step is answered once).
  ++answered_;
  const auto& [step, published] = published_[static_cast<std::size_t>(g.step) % published_.size()];
  if (step == g.step) {
    const double us = std::chrono::duration<double, std::micro>(received - published).count();
    latency_us_.add(us);
    if (write_latency && !lockstep()) write_latency(g.step, us);
  } else {
    ++latency_unmeasured_;
  }
  last_input_received_ = received;
  // Realtime keeps the latest for the next tick; lockstep's step k ends with gamma_k.
  if (!lockstep()) {
    latest_gamma_ = to_vector<kSurfaces>(g.gamma);
    latest_lineage_ = lineage_of(g);
    return;
  }
  const Lineage lineage = lineage_of(g);
  row_.gamma = to_vector<kSurfaces>(g.gamma);
  row_.r = lineage.r;
  row_.v = lineage.v;
  row_.u = lineage.u;
  complete_step(io_.now());
}

// Ends step k: records the row, integrates to x_{k+1}, publishes it (or ends the run).
void PlantNode::complete_step(TimePoint now) {
  if (!lockstep()) {
    // Realtime rows carry the gamma the plant integrates with and the r, v, u that produced it.
    row_.r = latest_lineage_.r;
    row_.v = latest_lineage_.v;
    row_.u = latest_lineage_.u;
    row_.gamma = latest_gamma_;
  }
  write_row(row_);
  metrics_.add(row_);
  plant_.step(row_.gamma, row_.t_s, scenario_.step_s);
  io_.output(k_, row_.t_s, lockstep() ? last_input_received_ : now);
  ++k_;
  if (k_ == steps_) return end_run();
  publish_state_now(now);
}

std::optional<TimePoint> PlantNode::next_wakeup() const {
  switch (phase_) {
    case Phase::kWaitingForServices:
      return created_ +
             std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(settings_.match_timeout_s));
    case Phase::kRunning:
      if (lockstep()) return after_ms(step_started_, settings_.lockstep_step_timeout_ms);
      return tick_time(k_ + 1);
    case Phase::kCollectingAnswers:
      return answers_deadline_;
  }
  return std::nullopt;
}

// Realtime: step k's state is published at run start + k dt (absolute, so no drift).
TimePoint PlantNode::tick_time(std::int64_t k) const {
  return run_started_ + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(static_cast<double>(k) * scenario_.step_s));
}

void PlantNode::on_wakeup(TimePoint now) {
  switch (phase_) {
    case Phase::kWaitingForServices:
      return io_.finish(exit_code::kStalled,
                        "services not READY after " + fmt::format("{:g}", settings_.match_timeout_s) + " s: " +
                            (ready_ ? services_not_ready() : (describe_unmatched ? describe_unmatched() : "")));
    case Phase::kRunning:
      if (lockstep()) return stall();
      // Tick jitter: how late this tick's wake-up is against its absolute schedule.
      tick_lateness_us_.add(std::chrono::duration<double, std::micro>(now - tick_time(k_ + 1)).count());
      if (now - tick_time(k_ + 1) > tick_time(1) - tick_time(0)) ++tick_overruns_;
      return complete_step(now);
    case Phase::kCollectingAnswers:
      return end_with_metrics();
  }
}

// The outputs of step k still missing (lockstep), in chain order, so the first names the service
// that holds up the rest. The plant reads only gamma_k; the others' progress is each one's last
// output step in its service_status, refreshed every status period (shorter than the step timeout).
std::string PlantNode::waiting_for() const {
  std::string missing;
  const std::pair<std::string_view, const char*> chain[] = {{name::kGuidance, topic::kReference},
                                                            {name::kController, topic::kVirtualCommand},
                                                            {name::kAllocator, topic::kSurfaceCommand},
                                                            {name::kActuatorBank, topic::kSurfaceState}};
  for (const auto& [service, t] : chain) {
    const auto it = peers_.find(std::string(service));
    if (it != peers_.end() && it->second.last_step >= k_) continue;
    missing += (missing.empty() ? "" : ", ") + std::string(t) + " (from " + std::string(service) + ")";
  }
  if (missing.empty()) missing = std::string(topic::kSurfaceState) + " (from " + std::string(name::kActuatorBank) + ")";
  return missing;
}

void PlantNode::stall() {
  io_.finish(exit_code::kStalled, "lockstep stalled at step " + std::to_string(k_) + ": waited " +
                                      fmt::format("{:g}", settings_.lockstep_step_timeout_ms) + " ms for " +
                                      waiting_for());
}

void PlantNode::end_run() {
  const double wall_s = std::chrono::duration<double>(io_.now() - run_started_).count();
  const LatencySummary l = summarize(latency_us_);
  io_.log(LogLevel::kInfo, fmt::format("plant: {} steps ({} s sim) in {:.3f} s wall ({:.2f}x real time); loop latency "
                                       "p50 {:.1f} us, p99 {:.1f} us, max {:.1f} us over {} steps",
                                       steps_, scenario_.duration_s, wall_s, scenario_.duration_s / wall_s, l.p50_us,
                                       l.p99_us, l.max_us, l.samples));
  phase_ = Phase::kCollectingAnswers;
  answers_deadline_ = after_ms(io_.now(), settings_.finish_timeout_ms);
  // The announcement: every other service answers with its own final status and exits.
  io_.set_state(ServiceState::kFinished, "run complete: " + std::to_string(steps_) + " steps");
  maybe_end_with_metrics();
}

void PlantNode::on_peer_status(const std::string& who, const PeerStatus& s) {
  peers_[who] = s;
  const ServiceState st = s.state;
  if (phase_ == Phase::kWaitingForServices) {
    if (st == ServiceState::kFailed || st == ServiceState::kStopped) {
      return io_.finish(exit_code::kPeerFailed, who + " is " + state_name(st) + " before the run: " + s.detail);
    }
    return maybe_start();
  }
  if (phase_ == Phase::kRunning) return on_peer_status_running(who, st, s);
  if (phase_ == Phase::kCollectingAnswers) maybe_end_with_metrics();
}

void PlantNode::on_peer_status_running(const std::string& who, ServiceState st, const PeerStatus& s) {
  if (!lockstep()) {
    // Lost: it said FAILED/STOPPED, or went silent (on_peer_silent); back once it works again.
    if (st == ServiceState::kFailed || st == ServiceState::kStopped) {
      return lose(who, std::string(state_name(st)) + ": " + s.detail);
    }
    if (working(st) && lost_.erase(who) > 0) {
      io_.log(LogLevel::kInfo, fmt::format("plant: {} is back ({}) at step {}", who, state_name(st), k_));
      io_.set_state(ServiceState::kRunning,
                    lost_.empty() ? "running realtime" : "running realtime without " + lost_names());
    }
    return;
  }
  if (st == ServiceState::kFailed || st == ServiceState::kStopped) {
    io_.finish(exit_code::kPeerFailed,
               who + " is " + state_name(st) + " at step " + std::to_string(k_) + ": " + s.detail);
  }
}

// Realtime: a service lost mid-run; the loop goes on (the actuator_bank fails safe when commands
// stop, the plant integrates with the surfaces' latest positions).
void PlantNode::lose(const std::string& who, const std::string& why) {
  if (!lost_.emplace(who, k_).second) return;
  io_.log(LogLevel::kWarn,
          fmt::format("plant: {} lost at step {} ({}); realtime: the loop goes on without it", who, k_, why));
  if (covered_by_twin(who)) {
    io_.log(LogLevel::kWarn, "plant: the other controller instance carries fcs/virtual_command (hot standby)");
  }
  io_.set_state(ServiceState::kRunning, "running realtime without " + lost_names());
}

std::string PlantNode::lost_names() const {
  std::string n;
  for (const auto& [who, step] : lost_) {
    n += (n.empty() ? "" : ", ") + who + " (since step " + std::to_string(step) + ")";
  }
  return n;
}

void PlantNode::on_peer_silent(const std::string& who) {
  if (phase_ == Phase::kCollectingAnswers) {
    // A controller instance that died near the end: its twin answers for fcs/virtual_command.
    if (covered_by_twin(who)) lost_.emplace(who, k_);
    return maybe_end_with_metrics();
  }
  if (phase_ == Phase::kRunning && !lockstep()) return lose(who, "service_status liveliness lost");
  std::string what = who + " went silent (service_status liveliness lost)";
  if (phase_ == Phase::kRunning) {
    what += " at step " + std::to_string(k_);
    if (lockstep()) what += ", which was waiting for " + waiting_for();
  }
  io_.finish(exit_code::kPeerFailed, what);
}

void PlantNode::maybe_end_with_metrics() {
  for (std::string_view s : services()) {
    if (s == name::kPlant) continue;
    if (lost_.count(std::string(s)) > 0) continue;  // lost and not back: no answer to wait for
    const auto it = peers_.find(std::string(s));
    if (it == peers_.end() || it->second.state != ServiceState::kFinished) return;
  }
  end_with_metrics();
}

RunReport PlantNode::make_report() const {
  RunReport r;
  r.metrics = metrics_.result();
  std::int64_t misses = 0;
  for (std::string_view s : services()) {
    if (s == name::kPlant) continue;
    const auto it = peers_.find(std::string(s));
    if (it == peers_.end()) continue;
    misses += static_cast<std::int64_t>(it->second.deadline_misses);
    r.peer_reports.push_back(it->second.final_report);
  }
  r.metrics.deadline_misses = misses;
  if (scenario_.fdir.enabled()) {
    r.metrics.fdir = run_fdir_metrics(scenario_, detections_, reported_faults_);
  }
  if (!lockstep()) {
    const LatencySummary l = summarize(latency_us_);
    r.extra["loop_latency_us.p50"] = l.p50_us;
    r.extra["loop_latency_us.p99"] = l.p99_us;
    r.extra["loop_latency_us.max"] = l.max_us;
    r.extra["loop_latency_samples"] = static_cast<double>(l.samples);
    r.extra["loop_latency_unmeasured"] = static_cast<double>(latency_unmeasured_);
    r.extra["loop_statistics_relative_error"] = latency_us_.relative_error();
    r.extra["realtime_steps_without_surface_state"] = static_cast<double>(steps_ - answered_);
    r.extra["realtime_tick_overruns"] = static_cast<double>(tick_overruns_);
    const LatencySummary j = summarize(tick_lateness_us_);
    r.extra["tick_jitter_us.p50"] = j.p50_us;
    r.extra["tick_jitter_us.p99"] = j.p99_us;
    r.extra["tick_jitter_us.max"] = j.max_us;
  }
  return r;
}

void PlantNode::end_with_metrics() {
  std::string unanswered;
  for (std::string_view s : services()) {
    if (s == name::kPlant) continue;
    const auto it = peers_.find(std::string(s));
    if ((it == peers_.end() || it->second.state != ServiceState::kFinished) && lost_.count(std::string(s)) == 0) {
      unanswered += (unanswered.empty() ? "" : ", ") + std::string(s);
    }
  }
  const RunReport report = make_report();
  write_report(report);
  for (const auto& [who, step] : lost_) {
    if (covered_by_twin(who)) continue;
    return io_.finish(exit_code::kPeerFailed, "run complete, but lost and not back: " + lost_names());
  }
  for (const auto& [who, step] : lost_) {
    io_.log(LogLevel::kInfo,
            fmt::format("plant: {} lost at step {}; its twin carried fcs/virtual_command to the end (hot standby)", who,
                        step));
  }
  if (!unanswered.empty()) {
    return io_.finish(exit_code::kPeerFailed, "run complete, but no FINISHED answer within " +
                                                  fmt::format("{:g}", settings_.finish_timeout_ms) + " ms from " +
                                                  unanswered);
  }
  if (!report.metrics.bounded)
    return io_.finish(exit_code::kFailed, "run complete, but the state left the finite range");
  io_.finish(exit_code::kOk, "run complete: " + std::to_string(steps_) + " steps");
}

}  // namespace fcs::node
