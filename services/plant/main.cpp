// fcs-plant: fcs/surface_state (gamma_k) -> Plant::step (RK4) -> fcs/aircraft_state (x_{k+1});
//   conducts the run (READY wait, lockstep steps or realtime ticks, FINISHED) and records
//   t, x, r, v, u, gamma of every step -> trace.csv, metrics.json
#include "fcs/closed_loop.hpp"
#include "fcs/io/metrics_json.hpp"
#include "fcs/io/trace_csv.hpp"
#include "fcs/metrics.hpp"
#include "fcs/model.hpp"
#include "fcs/service/service.hpp"
#include "fcs/service/translate.hpp"
#include "fcs/trace.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <vector>

namespace fcs::service {
namespace {

struct LatencySummary {
  double p50_us = 0.0, p99_us = 0.0, max_us = 0.0;
  std::size_t samples = 0;
};

// Nearest-rank percentiles of the per-step loop latencies.
LatencySummary summarize(std::vector<double> us) {
  LatencySummary s;
  s.samples = us.size();
  if (us.empty()) return s;
  std::sort(us.begin(), us.end());
  s.p50_us = percentile_nearest_rank(us, 50.0);
  s.p99_us = percentile_nearest_rank(us, 99.0);
  s.max_us = us.back();
  return s;
}

class PlantService final : public Service {
 public:
  PlantService(RunContext ctx, EventQueue& events)
      : Service(name::kPlant, std::move(ctx), events),
        plant_(scenario_.aircraft, scenario_.initial_state),
        metrics_(scenario_.aircraft.effectiveness(), scenario_.aircraft.limits),
        steps_(scenario_.steps()),
        surface_state_gate_(make_gate()),
        state_writer_(publish_loop<msg::AircraftState>(topic::kAircraftState)),
        publish_time_ns_(static_cast<std::size_t>(steps_), 0),
        answered_(static_cast<std::size_t>(steps_), false) {
    const std::string& out = ctx_.options.out_dir;
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec) throw std::runtime_error("cannot create output directory " + out + ": " + ec.message());
    trace_ = std::make_unique<io::TraceCsvWriter>(out + "/trace.csv");
    // Until the first surface state arrives (realtime), the surfaces are where the bank starts.
    latest_gamma_ = make_actuator_bank(scenario_).output();

    // The plant's only loop input: gamma_k carries the r_k, v_k and u_k that produced it (its lineage).
    subscribe_loop<msg::SurfaceState>(topic::kSurfaceState, surface_state_gate_,
                                      [this](const msg::SurfaceState& g, const SampleMeta& meta) { on_surface_state(g, meta); });
    set_ceilings(-1);
  }

 private:
  enum class Phase { kWaitingForServices, kRunning, kCollectingAnswers };

  // ---- start ----
  void on_ready() override { maybe_start(); }

  // The services the plant conducts: the five, and the hot-standby controller when the run has one
  // (--standby-controller): it must be READY before step 0 so that it sees every sample.
  std::vector<std::string_view> services() const {
    std::vector<std::string_view> v(kServiceNames.begin(), kServiceNames.end());
    if (ctx_.options.standby_controller) v.push_back(name::kControllerStandby);
    return v;
  }
  // A lost controller instance whose twin is still in the loop: with a hot standby the run does not
  // miss it (fcs/virtual_command's EXCLUSIVE ownership hands the readers the twin's commands).
  bool covered_by_twin(const std::string& who) const {
    if (!ctx_.options.standby_controller) return false;
    const std::string_view twin = who == name::kController          ? name::kControllerStandby
                                  : who == name::kControllerStandby ? name::kController
                                                                    : std::string_view();
    return !twin.empty() && lost_.count(std::string(twin)) == 0;
  }

  void maybe_start() {
    if (phase_ != Phase::kWaitingForServices || !ready()) return;
    for (std::string_view s : services()) {
      if (s == name::kPlant) continue;
      const auto it = peers().find(std::string(s));
      if (it == peers().end()) return;
      const auto st = it->second.state();
      if (st != msg::SERVICE_READY && st != msg::SERVICE_RUNNING) return;
    }
    phase_ = Phase::kRunning;
    run_started_ = Clock::now();
    // One sample per step, allocated here rather than on the per-step path.
    latency_us_.reserve(static_cast<std::size_t>(steps_));
    latency_step_.reserve(static_cast<std::size_t>(steps_));
    if (mode_ == Mode::kRealtime) tick_lateness_us_.reserve(static_cast<std::size_t>(steps_));
    const double waited_s = std::chrono::duration<double>(run_started_ - created_).count();
    spdlog::info("plant: all five services READY{} after {:.3f} s; starting step 0 of {} ({})",
                 ctx_.options.standby_controller ? " (and the hot standby controller_standby)" : "", waited_s, steps_,
                 mode_name(mode_));
    set_state(msg::SERVICE_RUNNING, "running " + std::string(mode_name(mode_)));
    publish_state(run_started_);
  }

  std::string services_not_ready() const {
    std::string s;
    for (std::string_view n : services()) {
      if (n == name::kPlant) continue;
      const auto it = peers().find(std::string(n));
      std::string st = it == peers().end() ? "not seen" : state_name(it->second.state());
      if (st == "READY" || st == "RUNNING") continue;
      s += (s.empty() ? "" : ", ") + std::string(n) + " (" + st + ")";
    }
    return s;
  }

  // ---- the loop ----
  void set_ceilings(std::int64_t k) {
    // No answer can exist for a state not yet published.
    surface_state_gate_.set_ceiling(k);
  }

  void publish_state(Clock::time_point now) {
    const double t_s = step_time(k_, scenario_.step_s);
    row_ = TraceRow{};
    row_.step = k_;
    row_.t_s = t_s;
    row_.x = plant_.state();
    step_started_ = now;
    set_ceilings(k_);
    const std::int64_t ns = to_ns(Clock::now());
    publish_time_ns_[static_cast<std::size_t>(k_)] = ns;
    if (!state_writer_.write(make_aircraft_state(k_, t_s, row_.x, ns))) {
      spdlog::warn("plant: writing aircraft state of step {} failed", k_);
    }
  }

  void on_surface_state(const msg::SurfaceState& g, const SampleMeta& meta) {
    const auto k = static_cast<std::size_t>(g.step());
    // Loop latency: state published -> matching surface state received (same step).
    latency_us_.push_back(static_cast<double>(to_ns(meta.received) - publish_time_ns_[k]) * 1e-3);
    latency_step_.push_back(g.step());
    answered_[k] = true;
    last_input_received_ = meta.received;
    // Realtime keeps the latest for the next tick; lockstep's step k ends with gamma_k.
    if (mode_ == Mode::kRealtime) {
      latest_gamma_ = surface_state_of(g);
      latest_lineage_ = lineage_of(g);
      return;
    }
    row_.gamma = surface_state_of(g);
    const Lineage l = lineage_of(g);
    row_.r = l.r;
    row_.v = l.v;
    row_.u = l.u;
    complete_step(Clock::now());
  }

  // Ends step k: records the row, integrates to x_{k+1}, publishes it (or ends the run).
  void complete_step(Clock::time_point now) {
    if (mode_ == Mode::kRealtime) {
      // Realtime rows carry the gamma the plant integrates with and the r, v, u that produced it.
      row_.r = latest_lineage_.r;
      row_.v = latest_lineage_.v;
      row_.u = latest_lineage_.u;
      row_.gamma = latest_gamma_;
    }
    trace_->write(row_);
    metrics_.add(row_);
    plant_.step(row_.gamma, row_.t_s, scenario_.step_s);
    record_output(k_, row_.t_s, mode_ == Mode::kLockstep ? last_input_received_ : now);
    ++k_;
    if (k_ == steps_) return end_run();
    publish_state(now);
  }

  // ---- timing: lockstep stall detection, realtime ticks, end-of-run answers ----
  std::optional<Clock::time_point> next_wakeup() const override {
    switch (phase_) {
      case Phase::kWaitingForServices:
        return created_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config_.match_timeout_s));
      case Phase::kRunning:
        if (mode_ == Mode::kLockstep) {
          return step_started_ + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double, std::milli>(config_.lockstep_step_timeout_ms));
        }
        return tick_time(k_ + 1);
      case Phase::kCollectingAnswers:
        return answers_deadline_;
    }
    return std::nullopt;
  }

  // Realtime: step k's state is published at run start + k dt on the steady clock (absolute, so no drift).
  Clock::time_point tick_time(std::int64_t k) const {
    return run_started_ + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(static_cast<double>(k) * scenario_.step_s));
  }

  void on_wakeup(Clock::time_point now) override {
    switch (phase_) {
      case Phase::kWaitingForServices:
        return finish(exit_code::kStalled, "services not READY after " + fmt::format("{:g}", config_.match_timeout_s) +
                                               " s: " + (ready() ? services_not_ready() : bus_.unmatched()));
      case Phase::kRunning:
        if (mode_ == Mode::kLockstep) return stall();
        // Tick jitter: how late this tick's wake-up is against its absolute schedule.
        tick_lateness_us_.push_back(std::chrono::duration<double, std::micro>(now - tick_time(k_ + 1)).count());
        if (now - tick_time(k_ + 1) > tick_time(1) - tick_time(0)) ++tick_overruns_;
        return complete_step(now);
      case Phase::kCollectingAnswers:
        return end_with_metrics();
    }
  }

  // The outputs of step k still missing (lockstep), in chain order, so the first one names the
  // service that holds up the rest: "fcs/virtual_command (from controller), fcs/surface_command (from
  // ...". The plant reads only gamma_k; the others' progress is each service's last output step in
  // its service_status (LoopStats.last_step), which every live service refreshes each status period
  // -- shorter than the step timeout and the liveliness lease -- so a status still behind step k is
  // a service that has not answered it.
  std::string waiting_for() const {
    std::string missing;
    const std::pair<std::string_view, const char*> chain[] = {{name::kGuidance, topic::kReference},
                                                              {name::kController, topic::kVirtualCommand},
                                                              {name::kAllocator, topic::kSurfaceCommand},
                                                              {name::kActuatorBank, topic::kSurfaceState}};
    for (const auto& [service, t] : chain) {
      const auto it = peers().find(std::string(service));
      if (it != peers().end() && it->second.loop().last_step() >= k_) continue;
      missing += (missing.empty() ? "" : ", ") + std::string(t) + " (from " + std::string(service) + ")";
    }
    if (missing.empty()) missing = std::string(topic::kSurfaceState) + " (from " + std::string(name::kActuatorBank) + ")";
    return missing;
  }

  void stall() {
    trace_->close();
    finish(exit_code::kStalled, "lockstep stalled at step " + std::to_string(k_) + ": waited " +
                                    fmt::format("{:g}", config_.lockstep_step_timeout_ms) + " ms for " + waiting_for());
  }

  // ---- end of run ----
  void end_run() {
    trace_->close();
    const double wall_s = std::chrono::duration<double>(Clock::now() - run_started_).count();
    const LatencySummary l = summarize(latency_us_);
    spdlog::info("plant: {} steps ({} s sim) in {:.3f} s wall ({:.2f}x real time); loop latency p50 {:.1f} us, "
                 "p99 {:.1f} us, max {:.1f} us over {} steps",
                 steps_, scenario_.duration_s, wall_s, scenario_.duration_s / wall_s, l.p50_us, l.p99_us, l.max_us,
                 l.samples);
    phase_ = Phase::kCollectingAnswers;
    answers_deadline_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double, std::milli>(config_.finish_timeout_ms));
    // The announcement: every other service answers with its own final status and exits.
    set_state(msg::SERVICE_FINISHED, "run complete: " + std::to_string(steps_) + " steps");
    maybe_end_with_metrics();
  }

  void on_peer_status(const msg::ServiceStatus& s) override {
    const auto st = s.state();
    if (phase_ == Phase::kWaitingForServices) {
      if (st == msg::SERVICE_FAILED || st == msg::SERVICE_STOPPED) {
        return finish(exit_code::kPeerFailed, s.service().to_string() + " is " + state_name(st) + " before the run: " +
                                              s.detail().to_string());
      }
      return maybe_start();
    }
    const std::string who = s.service().to_string();
    if (phase_ == Phase::kRunning && mode_ == Mode::kRealtime) {
      // Realtime (docs/RESILIENCE.md): the loop survives the loss of any other service, and takes a
      // restarted one back. Lost: it said FAILED/STOPPED, or went silent (on_peer_silent).
      if (st == msg::SERVICE_FAILED || st == msg::SERVICE_STOPPED) {
        return lose(who, std::string(state_name(st)) + ": " + s.detail().to_string());
      }
      const bool working = st == msg::SERVICE_READY || st == msg::SERVICE_RUNNING || st == msg::SERVICE_FAILSAFE;
      if (working && lost_.erase(who) > 0) {
        spdlog::info("plant: {} is back ({}) at step {}", who, state_name(st), k_);
        set_state(msg::SERVICE_RUNNING, lost_.empty() ? "running realtime" : "running realtime without " + lost_names());
      }
      return;
    }
    if (phase_ == Phase::kRunning && (st == msg::SERVICE_FAILED || st == msg::SERVICE_STOPPED)) {
      if (trace_) trace_->close();
      return finish(exit_code::kPeerFailed, s.service().to_string() + " is " + state_name(st) + " at step " +
                                            std::to_string(k_) + ": " + s.detail().to_string());
    }
    if (phase_ == Phase::kCollectingAnswers) maybe_end_with_metrics();
  }

  // Realtime: a service lost mid-run; the loop goes on (the actuator_bank fails safe when commands
  // stop, the plant integrates with the surfaces' latest positions).
  void lose(const std::string& who, const std::string& why) {
    if (!lost_.emplace(who, k_).second) return;
    spdlog::warn("plant: {} lost at step {} ({}); realtime: the loop goes on without it", who, k_, why);
    if (covered_by_twin(who)) spdlog::warn("plant: the other controller instance carries fcs/virtual_command (hot standby)");
    set_state(msg::SERVICE_RUNNING, "running realtime without " + lost_names());
  }
  std::string lost_names() const {
    std::string n;
    for (const auto& [who, step] : lost_) n += (n.empty() ? "" : ", ") + who + " (since step " + std::to_string(step) + ")";
    return n;
  }

  void on_peer_silent(const std::string& service) override {
    if (phase_ == Phase::kCollectingAnswers) {
      // A controller instance that died near the end: its twin answers for fcs/virtual_command.
      if (covered_by_twin(service)) lost_.emplace(service, k_);
      return maybe_end_with_metrics();
    }
    if (phase_ == Phase::kRunning && mode_ == Mode::kRealtime) return lose(service, "service_status liveliness lost");
    if (trace_) trace_->close();
    std::string what = service + " went silent (service_status liveliness lost)";
    if (phase_ == Phase::kRunning) {
      what += " at step " + std::to_string(k_);
      if (mode_ == Mode::kLockstep) what += ", which was waiting for " + waiting_for();
    }
    finish(exit_code::kPeerFailed, what);
  }

  void maybe_end_with_metrics() {
    for (std::string_view s : services()) {
      if (s == name::kPlant) continue;
      if (lost_.count(std::string(s)) > 0) continue;  // lost and not back: no answer to wait for
      const auto it = peers().find(std::string(s));
      if (it == peers().end() || it->second.state() != msg::SERVICE_FINISHED) return;
    }
    end_with_metrics();
  }

  void end_with_metrics() {
    RunMetrics m = metrics_.result();
    // Every service's deadline misses, as each reported them last.
    std::int64_t misses = static_cast<std::int64_t>(deadline_misses());
    std::string unanswered;
    for (std::string_view s : services()) {
      if (s == name::kPlant) continue;
      const auto it = peers().find(std::string(s));
      if ((it == peers().end() || it->second.state() != msg::SERVICE_FINISHED) && lost_.count(std::string(s)) == 0) {
        unanswered += (unanswered.empty() ? "" : ", ") + std::string(s);
      }
      if (it == peers().end()) continue;
      const msg::ServiceStatus& st = it->second;
      misses += static_cast<std::int64_t>(st.deadline_misses_requested() + st.deadline_misses_offered());
      spdlog::info("plant: {} final: {}, deadline misses {}, rejected non_finite={} out_of_range={} stale={} "
                   "duplicate={} out_of_sequence={} malformed={} unexpected_writer={}, {} outputs, processing mean {:.1f} us max {:.1f} us",
                   s, state_name(st.state()), st.deadline_misses_requested() + st.deadline_misses_offered(),
                   st.rejected_non_finite(), st.rejected_out_of_range(), st.rejected_stale(), st.rejected_duplicate(),
                   st.rejected_out_of_sequence(), st.rejected_malformed(), st.rejected_unexpected_writer(), st.loop().steps_processed(), st.loop().processing_time_mean_us(),
                   st.loop().processing_time_max_us());
    }
    spdlog::info("plant final: deadline misses {}, rejected {} ({})", deadline_misses(), rejections().total(),
                 rejections().summary());
    m.deadline_misses = misses;

    std::map<std::string, double> extra;
    if (mode_ == Mode::kRealtime) {
      const LatencySummary l = summarize(latency_us_);
      extra["loop_latency_us.p50"] = l.p50_us;
      extra["loop_latency_us.p99"] = l.p99_us;
      extra["loop_latency_us.max"] = l.max_us;
      extra["loop_latency_samples"] = static_cast<double>(l.samples);
      extra["realtime_steps_without_surface_state"] =
          static_cast<double>(std::count(answered_.begin(), answered_.end(), false));
      extra["realtime_tick_overruns"] = static_cast<double>(tick_overruns_);
      const LatencySummary j = summarize(tick_lateness_us_);
      extra["tick_jitter_us.p50"] = j.p50_us;
      extra["tick_jitter_us.p99"] = j.p99_us;
      extra["tick_jitter_us.max"] = j.max_us;
    }
    const std::string path = ctx_.options.out_dir + "/metrics.json";
    io::write_metrics_json(path, m, scenario_.name, extra);
    if (mode_ == Mode::kRealtime) {
      io::write_loop_latency_csv(ctx_.options.out_dir + "/loop_latency.csv", latency_step_, latency_us_);
      spdlog::info("plant: wrote {0}/trace.csv, {1} and {0}/loop_latency.csv", ctx_.options.out_dir, path);
    } else {
      spdlog::info("plant: wrote {}/trace.csv and {}", ctx_.options.out_dir, path);
    }

    for (const auto& [who, step] : lost_) {
      if (covered_by_twin(who)) continue;
      return finish(exit_code::kPeerFailed, "run complete, but lost and not back: " + lost_names());
    }
    for (const auto& [who, step] : lost_) {
      spdlog::info("plant: {} lost at step {}; its twin carried fcs/virtual_command to the end (hot standby)", who, step);
    }
    if (!unanswered.empty()) {
      return finish(exit_code::kPeerFailed, "run complete, but no FINISHED answer within " +
                                            fmt::format("{:g}", config_.finish_timeout_ms) + " ms from " + unanswered);
    }
    if (!m.bounded) return finish(exit_code::kFailed, "run complete, but the state left the finite range");
    finish(exit_code::kOk, "run complete: " + std::to_string(steps_) + " steps");
  }

  Plant plant_;
  MetricsAccumulator metrics_;
  std::unique_ptr<io::TraceCsvWriter> trace_;
  const std::int64_t steps_;
  StepGate surface_state_gate_;
  Writer<msg::AircraftState>& state_writer_;

  Phase phase_ = Phase::kWaitingForServices;
  const Clock::time_point created_ = Clock::now();
  Clock::time_point run_started_;
  Clock::time_point step_started_;
  Clock::time_point answers_deadline_;
  Clock::time_point last_input_received_;
  std::int64_t k_ = 0;
  TraceRow row_;

  Lineage latest_lineage_;  // realtime: of the latest surface state
  SurfaceVector latest_gamma_ = SurfaceVector::Zero();

  std::vector<std::int64_t> publish_time_ns_;
  std::vector<bool> answered_;
  std::vector<double> latency_us_;
  std::vector<std::int64_t> latency_step_;  // the step of each latency_us_ sample
  std::vector<double> tick_lateness_us_;  // realtime: wake-up time - scheduled tick time, per step (us)
  std::int64_t tick_overruns_ = 0;
  std::map<std::string, std::int64_t> lost_;  // realtime: services lost mid-run and not back -> step
};

}  // namespace
}  // namespace fcs::service

int main(int argc, char** argv) {
  using namespace fcs::service;
  const ServiceInfo info{name::kPlant, "fcs-plant",
                         "the aircraft (RK4, eq. 45-49); conducts the run and writes trace.csv and metrics.json", true};
  return service_main(argc, argv, info, [](RunContext ctx, EventQueue& events) {
    return std::make_unique<PlantService>(std::move(ctx), events);
  });
}
