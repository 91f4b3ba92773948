// Allocator solve time on the ICE101 problem: pseudo_inverse, redistributed_pseudo_inverse and
// wls, each over two sweeps of v, the per-solve median and worst, and the ratio to the pseudo-inverse
// measured in the same run. Target: wls median <= 2 us.
//
//   box   1000 demands v (5 magnitudes 0.1 ... 4 rad/s^2 x 200 directions), in an order that jumps
//         between directions, against the position box only (Allocator::allocate). Most of the large
//         ones saturate, so the constrained methods work hardest here; wls warm-starts from the last.
//   loop  the 20 000 v of the paper-deadzone run, through AllocationStage at dt = 1 ms (position box
//         intersected with the per-step rate box), exactly what the closed loop does each step.
//
// Each solve is timed on its own (the TSC around the call, the timer's own cost subtracted); a
// benchmark iteration is one pass over the sweep, and each solve keeps its fastest time over the passes,
// so median / p99 / worst are over the v of the sweep, not over noise. Counters per benchmark:
//   median_ns, p99_ns, worst_ns      per solve, over the sweep
//   ratio_median_to_pinv             median / the pseudo-inverse's median on the same sweep, same run
//   wls_median_target_met            (wls only) 1 when median <= 2000 ns
// A summary table follows the benchmark output.
#include "fcs/allocator.hpp"
#include "fcs/components.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/config/node_settings.hpp"
#include "fcs/loop/fly.hpp"

#include <benchmark/benchmark.h>

#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace {

// Per-solve timer: the TSC where there is one (a cycle's resolution; steady_clock ticks too coarsely
// for a 20 ns pseudo-inverse), calibrated against steady_clock; steady_clock elsewhere.
#if defined(__x86_64__) || defined(__i386__)
inline std::uint64_t ticks() {
  _mm_lfence();
  const std::uint64_t t = __rdtsc();
  _mm_lfence();
  return t;
}
const char* const kTimerName = "TSC";
#else
inline std::uint64_t ticks() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count());
}
const char* const kTimerName = "steady_clock";
#endif

double ns_per_tick() {
  static const double r = [] {
    const auto c0 = std::chrono::steady_clock::now();
    const std::uint64_t t0 = ticks();
    while (std::chrono::steady_clock::now() - c0 < std::chrono::milliseconds(50)) {
    }
    const auto c1 = std::chrono::steady_clock::now();
    const std::uint64_t t1 = ticks();
    return std::chrono::duration<double, std::nano>(c1 - c0).count() / static_cast<double>(t1 - t0);
  }();
  return r;
}
constexpr double kWlsTargetNs = 2000.0;

std::string config_path(const std::string& rel) { return std::string(FCS_SOURCE_DIR) + "/config/" + rel; }

// paper-deadzone with the named allocator preset (loaded once per allocator).
const fcs::Scenario& scenario_for(const std::string& allocator) {
  static std::map<std::string, fcs::Scenario> cache;
  auto it = cache.find(allocator);
  if (it == cache.end()) {
    fcs::Scenario s = fcs::config::load_scenario(config_path("scenarios/paper-deadzone.yaml"));
    s.allocator = fcs::config::load_allocator(config_path("allocators/" + allocator + ".yaml"));
    s.allocator.name = allocator;
    s.allocator.reconfiguration = fcs::Reconfiguration::kNone;
    it = cache.emplace(allocator, std::move(s)).first;
  }
  return it->second;
}

// 200 directions on a Fibonacci sphere x 5 magnitudes; consecutive demands are far apart.
const std::vector<fcs::AxisVector>& box_sweep() {
  static const std::vector<fcs::AxisVector> v = [] {
    std::vector<fcs::AxisVector> out;
    const double mags[] = {0.1, 0.5, 1.0, 2.0, 4.0};
    const int n = 200;
    const double golden = fcs::kPi * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
      const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z), phi = golden * i;
      const fcs::AxisVector d(r * std::cos(phi), r * std::sin(phi), z);
      for (double m : mags) out.push_back(m * d);
    }
    // Interleave so that each demand differs from the last in direction and magnitude.
    std::vector<fcs::AxisVector> mixed;
    for (std::size_t k = 0; k < out.size(); ++k) mixed.push_back(out[(k * 7919) % out.size()]);
    return mixed;
  }();
  return v;
}

// The controller's demands over the paper-deadzone run (pseudo-inverse loop).
const std::vector<fcs::AxisVector>& loop_sweep() {
  static const std::vector<fcs::AxisVector> v = [] {
    const fcs::Scenario& s = scenario_for("pseudo_inverse");
    std::vector<fcs::AxisVector> out;
    fcs::fly(s, fcs::config::node_settings_for(std::string(FCS_SOURCE_DIR) + "/config/scenarios/paper-deadzone.yaml"),
             [&](const fcs::TraceRow& row, const fcs::ControllerDiagnostics&) { out.push_back(row.v); });
    return out;
  }();
  return v;
}

// The timer's own cost (two reads back to back), subtracted from every solve.
double clock_overhead_ns() {
  static const double ns = [] {
    std::uint64_t best = std::numeric_limits<std::uint64_t>::max();
    for (int i = 0; i < 100000; ++i) {
      const std::uint64_t a = ticks();
      const std::uint64_t b = ticks();
      best = std::min(best, b - a);
    }
    return static_cast<double>(best) * ns_per_tick();
  }();
  return ns;
}

enum class Sweep { kBox, kLoop };
const char* sweep_name(Sweep s) { return s == Sweep::kBox ? "box" : "loop"; }

// One pass over the sweep with fresh allocator state; per-solve times (ns) go into best (min so far).
// The pseudo-inverse (a 5x3 gain times v, some 20 ns) is timed over a batch of kBatch repeats of each v
// and divided, as the timer's granularity (10 ns here) would otherwise dominate; its work does not
// depend on state, so the repeats cost what the single solve does. The others are timed one solve each.
constexpr int kBatch = 64;
void timed_pass(const std::string& allocator, Sweep sweep, std::vector<double>& best) {
  const fcs::Scenario& s = scenario_for(allocator);
  const int reps = allocator == "pseudo_inverse" ? kBatch : 1;
  const double overhead = clock_overhead_ns(), scale = ns_per_tick() / reps;
  if (sweep == Sweep::kBox) {
    const std::vector<fcs::AxisVector>& vs = box_sweep();
    std::unique_ptr<fcs::Allocator> a = fcs::make_allocator(s);
    fcs::AllocationBounds box;
    for (int i = 0; i < fcs::kSurfaces; ++i) {
      box.lower[i] = s.aircraft.limits[static_cast<std::size_t>(i)].position_min_rad;
      box.upper[i] = s.aircraft.limits[static_cast<std::size_t>(i)].position_max_rad;
    }
    for (std::size_t k = 0; k < vs.size(); ++k) {
      const std::uint64_t t0 = ticks();
      for (int rep = 0; rep < reps; ++rep) {
        fcs::AllocationResult r = a->allocate(vs[k], box);
        benchmark::DoNotOptimize(r);
      }
      const std::uint64_t t1 = ticks();
      best[k] = std::min(best[k], static_cast<double>(t1 - t0) * scale - overhead / reps);
    }
  } else {
    const std::vector<fcs::AxisVector>& vs = loop_sweep();
    fcs::AllocationStage stage = fcs::make_allocation_stage(s);
    for (std::size_t k = 0; k < vs.size(); ++k) {
      const std::uint64_t t0 = ticks();
      for (int rep = 0; rep < reps; ++rep) {
        fcs::AllocationResult r = stage.allocate(vs[k], s.step_s);
        benchmark::DoNotOptimize(r);
      }
      const std::uint64_t t1 = ticks();
      best[k] = std::min(best[k], static_cast<double>(t1 - t0) * scale - overhead / reps);
    }
  }
}

std::size_t sweep_size(Sweep s) { return s == Sweep::kBox ? box_sweep().size() : loop_sweep().size(); }

struct Stats {
  double median = 0, p99 = 0, worst = 0, mean = 0;
};
Stats stats_of(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  Stats s;
  s.median = t[t.size() / 2];
  s.p99 = t[std::min(t.size() - 1, static_cast<std::size_t>(0.99 * static_cast<double>(t.size())))];
  s.worst = t.back();
  for (double x : t) s.mean += x;
  s.mean /= static_cast<double>(t.size());
  return s;
}

// The pseudo-inverse reference on a sweep, measured once per run: after a warm-up pass, at least 10
// passes and 0.5 s, each v keeping its fastest time (as in the benchmarks themselves).
const Stats& pinv_reference(Sweep sweep) {
  static std::map<Sweep, Stats> ref;
  auto it = ref.find(sweep);
  if (it == ref.end()) {
    std::vector<double> warm(sweep_size(sweep), std::numeric_limits<double>::infinity());
    timed_pass("pseudo_inverse", sweep, warm);
    std::vector<double> best(sweep_size(sweep), std::numeric_limits<double>::infinity());
    const auto t0 = std::chrono::steady_clock::now();
    for (int pass = 0; pass < 10 || std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(500); ++pass) {
      timed_pass("pseudo_inverse", sweep, best);
    }
    it = ref.emplace(sweep, stats_of(best)).first;
  }
  return it->second;
}

struct Row {
  std::string allocator, sweep;
  Stats stats;
  double ratio;
};
// Google Benchmark calls a benchmark more than once (to size its iterations): the last call, with the
// most passes, is the one reported.
std::vector<Row>& summary() {
  static std::vector<Row> rows;
  return rows;
}
void record(const Row& row) {
  for (Row& r : summary()) {
    if (r.allocator == row.allocator && r.sweep == row.sweep) {
      r = row;
      return;
    }
  }
  summary().push_back(row);
}

void BM_Allocator(benchmark::State& state, const char* allocator, Sweep sweep) {
  const std::size_t n = sweep_size(sweep);
  const Stats& ref = pinv_reference(sweep);
  std::vector<double> best(n, std::numeric_limits<double>::infinity());
  for (auto _ : state) timed_pass(allocator, sweep, best);
  const Stats st = stats_of(best);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(n));
  state.counters["median_ns"] = st.median;
  state.counters["p99_ns"] = st.p99;
  state.counters["worst_ns"] = st.worst;
  state.counters["ratio_median_to_pinv"] = st.median / ref.median;
  if (std::string(allocator) == "wls") state.counters["wls_median_target_met"] = st.median <= kWlsTargetNs ? 1 : 0;
  record({allocator, sweep_name(sweep), st, st.median / ref.median});
}

}  // namespace

BENCHMARK_CAPTURE(BM_Allocator, pinv_box, "pseudo_inverse", Sweep::kBox)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Allocator, rpi_box, "redistributed_pseudo_inverse", Sweep::kBox)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Allocator, wls_box, "wls", Sweep::kBox)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Allocator, pinv_loop, "pseudo_inverse", Sweep::kLoop)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Allocator, rpi_loop, "redistributed_pseudo_inverse", Sweep::kLoop)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Allocator, wls_loop, "wls", Sweep::kLoop)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();

  std::printf("\nper-solve time over each sweep (fastest of the passes per v; %s timer, its cost %.1f ns subtracted)\n",
              kTimerName, clock_overhead_ns());
  std::printf(
      "  box: %zu demands v against the position box; loop: the %zu v of paper-deadzone through "
      "AllocationStage (dt 1 ms)\n",
      box_sweep().size(), loop_sweep().size());
  std::printf("%-30s %-5s %10s %10s %10s %10s %12s\n", "allocator", "sweep", "median_us", "p99_us", "worst_us",
              "mean_us", "median/pinv");
  for (const Row& r : summary()) {
    std::printf("%-30s %-5s %10.3f %10.3f %10.3f %10.3f %12.2f\n", r.allocator.c_str(), r.sweep.c_str(),
                r.stats.median / 1000.0, r.stats.p99 / 1000.0, r.stats.worst / 1000.0, r.stats.mean / 1000.0, r.ratio);
  }
  bool any = false;
  for (const Row& r : summary()) {
    if (r.allocator != "wls") continue;
    any = true;
    const bool ok = r.stats.median <= kWlsTargetNs;
    std::printf("target wls median <= %.1f us on the %s sweep: %s (%.3f us)\n", kWlsTargetNs / 1000.0, r.sweep.c_str(),
                ok ? "MET" : "NOT MET", r.stats.median / 1000.0);
  }
  if (!any) std::printf("target wls median <= 2 us: not measured (wls filtered out)\n");
  return 0;
}
