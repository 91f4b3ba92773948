#include "fcs/campaign/runner.hpp"

#include "fcs/config/loader.hpp"
#include "fcs/config/node_settings.hpp"
#include "fcs/loop/fly.hpp"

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
  if (threads < 1) throw std::invalid_argument("fly_runs: threads must be >= 1");
  if (last < first) throw std::invalid_argument("fly_runs: last < first");
  const node::NodeSettings settings = settings_of(c);
  std::vector<RunResult> results(static_cast<std::size_t>(last - first));
  std::atomic<std::int64_t> next{first};
  std::atomic<bool> stop{false};
  std::mutex mutex;  // guards finished, failure and on_done
  std::int64_t finished = 0;
  std::exception_ptr failure;
  auto work = [&] {
    while (!stop.load()) {
      const std::int64_t run = next.fetch_add(1);
      if (run >= last) return;
      try {
        results[static_cast<std::size_t>(run - first)] = fly_run_with(c, settings, seed, run);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
        return;
      }
      const std::lock_guard<std::mutex> lock(mutex);
      ++finished;
      if (on_done) on_done(finished);
    }
  };
  const auto n = static_cast<std::size_t>(std::min<std::int64_t>(threads, std::max<std::int64_t>(1, last - first)));
  std::vector<std::thread> pool;
  for (std::size_t i = 1; i < n; ++i) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return results;
}

bool departed(const Campaign& c, const RunMetrics& m) {
  return !m.bounded || !(m.max_abs_alpha_deg <= c.departure.max_abs_alpha_deg) ||
         !(m.max_abs_beta_deg <= c.departure.max_abs_beta_deg) || !(m.max_abs_p_deg_s <= c.departure.max_abs_p_deg_s);
}

}  // namespace fcs::campaign
