// fcs-bench-campaign: Monte Carlo throughput against threads, and the campaign's cost per run against
// flying the same scenarios directly, in one run:
//   0. the base scenario, flown once as fcs-sim flies it (fly, no I/O);
//   1. direct: every (run, variant) scenario of the campaign built beforehand, then flown one after the
//      other the same way: the per-run baseline for the same work; and the same split over 2 (or
//      --threads-max) plain threads: what this machine gives two independent CPU-bound threads right now;
//   2. the campaign (fcs::campaign::fly_runs: sampling, scenario building, envelope, metrics) on 1 thread
//      and on 2 (or --threads-max) threads; all of these alternated --repeats times; medians.
// Ratios: speedup = runs/s on T threads / runs/s on 1 thread; machine speedup = the direct runs on T
// plain threads against one (the ceiling other processes leave); efficiency = speedup / machine
// speedup; work ratio = CPU s on T threads / CPU s on 1 thread (1.0: threads add no work); overhead =
// campaign time per run on 1 thread / direct time per run; real-time factor per core = simulated s /
// CPU s of the direct runs.
// --json prints one JSON object. Not a test: missed targets are reported; the exit status is 0 whenever
// it measured.
#include "fcs/campaign/campaign.hpp"
#include "fcs/campaign/runner.hpp"
#include "fcs/campaign/sample.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/config/node_settings.hpp"
#include "fcs/loop/fly.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Timing {
  double wall_s = 0.0;
  double cpu_s = 0.0;
};

template <class F>
Timing timed(F&& f) {
  const double c0 = cpu_s();
  const auto t0 = Clock::now();
  f();
  return {std::chrono::duration<double>(Clock::now() - t0).count(), cpu_s() - c0};
}

// One flight as fcs-sim flies it (fly, no I/O); its RMS alpha keeps it from being optimised away.
double checksum_of(const fcs::Scenario& s, const fcs::node::NodeSettings& settings) {
  return fcs::fly(s, settings).metrics.rms_alpha_deg;
}

double load_average_1min() {
  double load = -1.0;
  if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &load) != 1) load = -1.0;
    std::fclose(f);
  }
  return load;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fcs-bench-campaign: campaign runs/s against threads, and per-run cost against direct runs"};
  std::string campaign_file = std::string(FCS_SOURCE_DIR) + "/config/campaigns/deadzone.yaml";
  std::int64_t runs = 16;
  int repeats = 3;
  int threads_max = static_cast<int>(std::max(2u, std::thread::hardware_concurrency()));
  bool json = false;
  app.add_option("--campaign", campaign_file, "campaign file (default: config/campaigns/deadzone.yaml)");
  app.add_option("--runs", runs, "runs per measurement (each flown with every variant)")->check(CLI::Range(1, 100000));
  app.add_option("--repeats", repeats, "measurements of each kind; medians are reported")->check(CLI::Range(1, 100));
  app.add_option("--threads-max", threads_max, "the multi-threaded measurement's thread count")
      ->check(CLI::Range(2, 1024));
  app.add_flag("--json", json, "print one JSON object");
  CLI11_PARSE(app, argc, argv);

  try {
    const fcs::campaign::Campaign c = fcs::campaign::load_campaign(campaign_file);
    const std::uint64_t seed = 1;
    const double variant_runs = static_cast<double>(runs) * static_cast<double>(c.variants.size());
    const double sim_s = variant_runs * c.duration();

    // 1. Direct: the same scenarios, built beforehand, flown as fcs-sim flies one.
    std::vector<fcs::Scenario> scenarios;
    for (std::int64_t r = 0; r < runs; ++r) {
      const fcs::campaign::Sample s = fcs::campaign::draw_sample(c, seed, r);
      for (std::size_t v = 0; v < c.variants.size(); ++v) scenarios.push_back(fcs::campaign::scenario_for(c, s, v));
    }
    std::vector<double> single_wall, direct_wall, direct_cpu, direct_n_wall, wall_1, cpu_1, wall_n, cpu_n;
    double checksum = 0.0;  // keeps the runs from being optimised away
    const fcs::node::NodeSettings settings =
        fcs::config::node_settings(fcs::config::load_services_config(c.services_file));
    auto fly = [&checksum, &settings](const fcs::Scenario& s) { checksum += checksum_of(s, settings); };
    for (int rep = 0; rep < repeats; ++rep) {
      single_wall.push_back(timed([&] { fly(c.base); }).wall_s);
      const Timing d = timed([&] {
        for (const fcs::Scenario& s : scenarios) fly(s);
      });
      direct_wall.push_back(d.wall_s);
      direct_cpu.push_back(d.cpu_s);
      // The same flights on threads_max plain threads (scenario i on thread i mod T).
      direct_n_wall.push_back(timed([&] {
                                std::vector<double> sums(static_cast<std::size_t>(threads_max), 0.0);
                                std::vector<std::thread> pool;
                                for (int t = 0; t < threads_max; ++t) {
                                  pool.emplace_back([&, t] {
                                    double local = 0.0;
                                    for (std::size_t i = static_cast<std::size_t>(t); i < scenarios.size();
                                         i += static_cast<std::size_t>(threads_max)) {
                                      local += checksum_of(scenarios[i], settings);
                                    }
                                    sums[static_cast<std::size_t>(t)] = local;
                                  });
                                }
                                for (auto& th : pool) th.join();
                                for (const double x : sums) checksum += x;
                              }).wall_s);
      // 2. The campaign on 1 and on threads_max threads, alternated so that load drifts hit both.
      const Timing one =
          timed([&] { checksum += static_cast<double>(fcs::campaign::fly_runs(c, seed, 0, runs, 1).size()); });
      wall_1.push_back(one.wall_s);
      cpu_1.push_back(one.cpu_s);
      const Timing many = timed(
          [&] { checksum += static_cast<double>(fcs::campaign::fly_runs(c, seed, 0, runs, threads_max).size()); });
      wall_n.push_back(many.wall_s);
      cpu_n.push_back(many.cpu_s);
    }
    const double single_ms = 1e3 * median(single_wall);
    const double direct_per_run_ms = 1e3 * median(direct_wall) / variant_runs;
    const double direct_cpu_per_run_ms = 1e3 * median(direct_cpu) / variant_runs;
    const double rate_1 = static_cast<double>(runs) / median(wall_1);
    const double rate_n = static_cast<double>(runs) / median(wall_n);
    const double speedup = rate_n / rate_1;
    const double work_ratio = median(cpu_n) / median(cpu_1);
    const double machine_speedup = median(direct_wall) / median(direct_n_wall);
    const double efficiency = speedup / machine_speedup;
    const double per_run_1_ms = 1e3 * median(wall_1) / variant_runs;
    const double overhead = per_run_1_ms / direct_per_run_ms;
    const double rtf_per_core = sim_s / median(direct_cpu);
    const double rtf_campaign_per_core = sim_s / median(cpu_1);
    const double load = load_average_1min();
    const bool speedup_met = speedup >= 1.8, rtf_met = rtf_per_core >= 1000.0;

    if (json) {
      std::printf(
          "{\n  \"campaign\": \"%s\", \"runs\": %lld, \"variants\": %zu, \"duration_s\": %g, \"repeats\": %d,\n",
          c.name.c_str(), static_cast<long long>(runs), c.variants.size(), c.duration(), repeats);
      std::printf("  \"machine\": {\"cpus\": %u, \"load_avg_1min_at_end\": %.2f},\n",
                  std::thread::hardware_concurrency(), load);
      std::printf("  \"base_scenario_single_run\": {\"scenario\": \"%s\", \"ms\": %.3f},\n", c.base.name.c_str(),
                  single_ms);
      std::printf(
          "  \"direct\": {\"per_run_ms\": %.3f, \"cpu_per_run_ms\": %.3f, \"real_time_factor_per_core\": %.1f},\n",
          direct_per_run_ms, direct_cpu_per_run_ms, rtf_per_core);
      std::printf(
          "  \"campaign_1_thread\": {\"runs_per_s\": %.3f, \"per_run_ms\": %.3f, \"real_time_factor_per_core\": "
          "%.1f},\n",
          rate_1, per_run_1_ms, rtf_campaign_per_core);
      std::printf(
          "  \"campaign_%d_threads\": {\"runs_per_s\": %.3f, \"cpu_s_median\": %.3f, \"cpu_s_1_thread_median\": "
          "%.3f},\n",
          threads_max, rate_n, median(cpu_n), median(cpu_1));
      std::printf(
          "  \"speedup\": %.3f, \"machine_speedup\": %.3f, \"efficiency\": %.3f, \"work_ratio\": %.4f, "
          "\"overhead\": %.4f, \"per_run_vs_single_run\": %.4f,\n",
          speedup, machine_speedup, efficiency, work_ratio, overhead, per_run_1_ms / single_ms);
      std::printf("  \"targets\": {\"speedup_ge_1.8\": %s, \"real_time_factor_per_core_ge_1000\": %s},\n",
                  speedup_met ? "true" : "false", rtf_met ? "true" : "false");
      std::printf("  \"checksum\": %.6g\n}\n", checksum);
      return 0;
    }
    std::printf(
        "fcs-bench-campaign: %s, %lld runs x %zu variants of %.1f s, %d repeats (medians); %u CPUs, load %.2f at the "
        "end\n\n",
        c.name.c_str(), static_cast<long long>(runs), c.variants.size(), c.duration(), repeats,
        std::thread::hardware_concurrency(), load);
    std::printf("  %-34s %12s %14s %12s\n", "", "runs/s", "ms per run", "cpu s");
    std::printf("  %-34s %12s %14.2f\n", ("single run of " + c.base.name).c_str(), "", single_ms);
    std::printf("  %-34s %12.2f %14.2f %12.3f\n", "direct (fly, as fcs-sim)",
                1e3 / direct_per_run_ms / static_cast<double>(c.variants.size()), direct_per_run_ms,
                median(direct_cpu));
    std::printf("  %-34s %12.2f %14.2f %12.3f\n", "campaign, 1 thread", rate_1, per_run_1_ms, median(cpu_1));
    char label[64];
    std::snprintf(label, sizeof label, "campaign, %d threads", threads_max);
    std::printf("  %-34s %12.2f %14.2f %12.3f\n\n", label, rate_n, 1e3 * median(wall_n) / variant_runs, median(cpu_n));
    std::printf("  (a run is one dispersed draw flown with all %zu variants; ms per run is per variant-run)\n\n",
                c.variants.size());
    std::printf("  speedup %d threads / 1 thread      %.2fx   (target >= 1.8x: %s)\n", threads_max, speedup,
                speedup_met ? "met" : "NOT met");
    std::printf(
        "  machine speedup, plain threads     %.2fx   (the direct runs on %d threads: what the machine gives)\n",
        machine_speedup, threads_max);
    std::printf("  efficiency (speedup / machine)     %.3f\n", efficiency);
    std::printf(
        "  cpu s %d threads / 1 thread        %.3f   (1.0: threads add no work; load average %.2f on %u CPUs)\n",
        threads_max, work_ratio, load, std::thread::hardware_concurrency());
    std::printf(
        "  campaign / direct time per run     %.3f   (the campaign's own cost: sampling, scenarios, envelope)\n",
        overhead);
    std::printf(
        "  campaign per run / single base run %.3f   (dispersed runs and variants differ from the base in cost)\n",
        per_run_1_ms / single_ms);
    std::printf("  real-time factor per core, direct  %.0fx   (target >= 1000x: %s)\n", rtf_per_core,
                rtf_met ? "met" : "NOT met");
    std::printf("  real-time factor per core, campaign %.0fx\n", rtf_campaign_per_core);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs-bench-campaign: %s\n", e.what());
    return 1;
  }
}
