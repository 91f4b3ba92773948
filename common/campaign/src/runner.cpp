#include "fcs/campaign/runner.hpp"

#include "fcs/components.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/config/node_settings.hpp"
#include "fcs/loop/fly.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace fcs::campaign {

namespace {
// Building a loop designs its controller through SLICOT/LAPACK (Fortran), whose thread safety is not
// documented: the design is made under this lock (a fraction of a percent of a run's time).
std::mutex design_mutex;

std::unique_ptr<ClosedLoop> make_loop(const Scenario& s, const node::NodeSettings& settings) {
  const std::lock_guard<std::mutex> lock(design_mutex);
  return std::make_unique<ClosedLoop>(s, settings);
}

// The nodes fly with the services' settings, as fcs-sim does.
node::NodeSettings settings_of(const Campaign& c) {
  if (c.services_file.empty()) {
    throw config::ConfigError(c.source_file +
                              ": no services.yaml beside the scenarios directory (the nodes' settings come from it)");
  }
  return config::node_settings(config::load_services_config(c.services_file));
}

RunResult fly_run_with(const Campaign& c, const node::NodeSettings& settings, std::uint64_t seed, std::int64_t run) {
  RunResult result;
  result.sample = draw_sample(c, seed, run);
  const std::int64_t stride = c.envelope_stride_steps();
  const auto samples = static_cast<std::size_t>(c.envelope_samples());
  result.reference_envelope.assign(3 * samples, std::numeric_limits<double>::quiet_NaN());
  bool have_reference = false;
  for (std::size_t v = 0; v < c.variants.size(); ++v) {
    VariantRun out;
    try {
      const Scenario s = scenario_for(c, result.sample, v);
      const std::unique_ptr<ClosedLoop> loop = make_loop(s, settings);
      out.envelope.reserve(3 * samples);
      const Flight flight = fly(*loop, [&](const TraceRow& row, const ControllerDiagnostics&) {
        const std::int64_t k = row.step;
        if (k % stride != 0) return;
        out.envelope.insert(out.envelope.end(), {row.x[0], row.x[1], row.x[2]});
        if (!have_reference) {
          const auto at = static_cast<std::size_t>(k / stride) * 3;
          for (std::size_t j = 0; j < 3; ++j) result.reference_envelope[at + j] = row.r[static_cast<int>(j)];
        }
      });
      out.metrics = flight.metrics;
      if (c.kind == CampaignKind::kFdir) out.fdir = fdir_outcome(c, s, flight);
      have_reference = true;
    } catch (const std::exception& e) {
      out = VariantRun{};
      out.error = e.what();
    }
    result.variants.push_back(std::move(out));
  }
  return result;
}

}  // namespace

RunResult fly_run(const Campaign& c, std::uint64_t seed, std::int64_t run) {
  return fly_run_with(c, settings_of(c), seed, run);
}

std::vector<RunResult> fly_runs(const Campaign& c, std::uint64_t seed, std::int64_t first, std::int64_t last,
                                int threads, const std::function<void(std::int64_t)>& on_done) {
  if (last < first) throw std::invalid_argument("fly_runs: last < first");
  std::vector<std::int64_t> runs;
  for (std::int64_t r = first; r < last; ++r) runs.push_back(r);
  std::vector<RunResult> results(runs.size());
  std::int64_t finished = 0;
  fly_run_list(c, seed, runs, threads, [&](RunResult&& r) {
    const auto at = static_cast<std::size_t>(r.sample.run - first);
    results[at] = std::move(r);
    if (on_done) on_done(++finished);
  });
  return results;
}

void fly_run_list(const Campaign& c, std::uint64_t seed, const std::vector<std::int64_t>& runs, int threads,
                  const std::function<void(RunResult&&)>& on_run) {
  if (threads < 1) throw std::invalid_argument("fly_runs: threads must be >= 1");
  const node::NodeSettings settings = settings_of(c);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;  // guards failure and on_run
  std::exception_ptr failure;
  auto work = [&] {
    while (!stop.load()) {
      const std::size_t i = next.fetch_add(1);
      if (i >= runs.size()) return;
      try {
        RunResult r = fly_run_with(c, settings, seed, runs[i]);
        const std::lock_guard<std::mutex> lock(mutex);
        if (!stop.load()) on_run(std::move(r));
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
        return;
      }
    }
  };
  const auto n = std::min<std::size_t>(static_cast<std::size_t>(threads), std::max<std::size_t>(1, runs.size()));
  std::vector<std::thread> pool;
  for (std::size_t i = 1; i < n; ++i) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

FdirOutcome fdir_outcome(const Campaign& c, const Scenario& s, const Flight& flight) {
  FdirOutcome out;
  out.false_alarm_t_s = std::numeric_limits<double>::quiet_NaN();
  if (!flight.metrics.fdir) return out;
  const FdirMetrics& m = *flight.metrics.fdir;
  out.detections = static_cast<std::int64_t>(m.detections.size());
  out.false_alarms = static_cast<std::int64_t>(m.false_alarms.size());
  out.missed = static_cast<std::int64_t>(m.missed.size());
  if (!m.false_alarms.empty()) {
    const FdirDetectionRecord& f = m.false_alarms.front();
    out.false_alarm_surface = kSurfaceNames[static_cast<std::size_t>(f.surface)];
    out.false_alarm_condition = f.condition;
    out.false_alarm_t_s = step_time(f.detection_step, s.step_s);
  }
  // The drawn faults follow the base scenario's in the scenario (scenario_for).
  const std::vector<InjectedFault> injected = injected_faults(s);
  const std::size_t first = injected.size() - static_cast<std::size_t>(c.fault_count);
  for (std::size_t k = first; k < injected.size(); ++k) {
    const InjectedFault& f = injected[k];
    FaultOutcome o;
    o.latency_ms = std::numeric_limits<double>::quiet_NaN();
    const auto d = std::find_if(m.detections.begin(), m.detections.end(), [&](const FdirDetectionRecord& r) {
      return r.surface == f.surface && r.onset_step == f.onset_step && r.injected_type == f.type;
    });
    if (d != m.detections.end()) {
      o.detected = true;
      o.condition = d->condition;
      o.latency_ms = d->latency_ms.value_or(o.latency_ms);
      // Its diagnosis as the fault ends: the last the FDIR announced for the surface until then.
      const std::int64_t end = f.end_step < 0 ? std::numeric_limits<std::int64_t>::max() : f.end_step;
      o.final_condition = o.condition;
      for (const node::EventRecord& e : flight.events) {
        if (e.surface != f.surface || e.step < d->detection_step || e.step >= end) continue;
        if (e.id == EventId::kFaultDetected || e.id == EventId::kFaultReclassified) o.final_condition = e.condition;
        if (e.id == EventId::kFaultRecovered) o.final_condition = condition_name(SurfaceCondition::kHealthy);
      }
    }
    out.faults.push_back(std::move(o));
  }
  return out;
}

bool departed(const Campaign& c, const RunMetrics& m) {
  return !m.bounded || !(m.max_abs_alpha_deg <= c.departure.max_abs_alpha_deg) ||
         !(m.max_abs_beta_deg <= c.departure.max_abs_beta_deg) || !(m.max_abs_p_deg_s <= c.departure.max_abs_p_deg_s);
}

}  // namespace fcs::campaign
