// fcs-bench-sim: where fcs-sim's time goes outside the simulation, in one run. Each measurement is
// repeated --repeats times, the kinds alternated so that all see the same machine; medians of the
// wall time and of the CPU time (this process's, or the child's for `process`: on a loaded machine
// the CPU time is the cost, the wall time includes the wait for a core):
//   simulation  fly() of the scenario with no output (ClosedLoop built and stepped to the end): the
//               baseline every other figure is divided by;
//   load        the scenario, aircraft, presets and services config read (config::load_scenario,
//               node_settings_for), as fcs-sim starts;
//   build       ClosedLoop constructed (the controller's design, the allocator's matrices) alone;
//   fly+sink    fly() with a row sink (the loop hands over each row and the controller's terms);
//   trace       fly() writing trace.csv as fcs-sim does (TraceCsvWriter), and metrics.json;
//   exec        fcs-sim --help spawned and waited for: exec, dynamic linking (LAPACK, SLICOT, yaml-cpp);
//   process     the whole fcs-sim process (--quiet), spawned and waited for.
// Ratios are against the simulation of the same run. --json prints one JSON object. Not a test: the
// exit status is 0 whenever it measured (2 for bad arguments).
#include "fcs/cli.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/config/node_settings.hpp"
#include "fcs/io/metrics_json.hpp"
#include "fcs/io/trace_csv.hpp"
#include "fcs/loop/fly.hpp"

#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

extern char** environ;

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Cost {
  double wall_s = 0.0, cpu_s = 0.0;
};

double cpu_of(const rusage& u) {
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// The wall and CPU time of f(); the CPU time is this process's, plus its waited-for children's.
Cost cost_of(const std::function<void()>& f) {
  rusage self0{}, kids0{}, self1{}, kids1{};
  getrusage(RUSAGE_SELF, &self0);
  getrusage(RUSAGE_CHILDREN, &kids0);
  const auto t0 = Clock::now();
  f();
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  getrusage(RUSAGE_SELF, &self1);
  getrusage(RUSAGE_CHILDREN, &kids1);
  return {wall, cpu_of(self1) - cpu_of(self0) + cpu_of(kids1) - cpu_of(kids0)};
}

// Runs argv to its end (output to /dev/null); throws when it cannot start or does not exit 0.
void run_process(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t quiet;
  posix_spawn_file_actions_init(&quiet);
  posix_spawn_file_actions_addopen(&quiet, 1, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &quiet, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&quiet);
  if (rc != 0) throw std::runtime_error("cannot start " + args[0]);
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(args[0] + " did not exit 0");
}

std::string beside_this_program(const std::string& name) {
  return (std::filesystem::read_symlink("/proc/self/exe").parent_path() / name).string();
}

}  // namespace

int main(int argc, char** argv) {
  try {
    CLI::App app{"fcs-bench-sim: fcs-sim's start-up, design and output against the simulation alone, in one run"};
    std::string scenario_path = std::string(FCS_SOURCE_DIR) + "/config/scenarios/paper-deadzone.yaml";
    std::string fcs_sim = beside_this_program("fcs-sim");
    std::string out_dir = "/tmp/fcs-bench-sim";
    int repeats = 15;
    bool json = false;
    app.add_option("--scenario", scenario_path, "scenario YAML (default: paper-deadzone)");
    app.add_option("--fcs-sim", fcs_sim, "the fcs-sim binary (default: beside this one)");
    app.add_option("--out", out_dir, "scratch directory for the traces (created; default /tmp/fcs-bench-sim)");
    app.add_option("--repeats", repeats, "measurements of each kind (median)")->check(CLI::Range(1, 1000));
    app.add_flag("--json", json, "print one JSON object");
    if (const auto code = fcs::tools::parse_command_line(app, argc, argv, "fcs-bench-sim")) return *code;

    std::filesystem::create_directories(out_dir);
    const fcs::Scenario scenario = fcs::config::load_scenario(scenario_path);
    const fcs::node::NodeSettings settings = fcs::config::node_settings_for(scenario_path);
    const std::vector<std::string> kinds = {"simulation", "load", "build", "fly+sink", "trace", "exec", "process"};
    std::map<std::string, std::vector<double>> s, cpu;
    const std::map<std::string, std::function<void()>> run = {
        {"simulation", [&] { fcs::fly(scenario, settings); }},
        {"load",
         [&] {
           const fcs::Scenario loaded = fcs::config::load_scenario(scenario_path);
           const fcs::node::NodeSettings n = fcs::config::node_settings_for(scenario_path);
           if (loaded.steps() != scenario.steps() || n.failsafe_hold_ms != settings.failsafe_hold_ms)
             throw std::logic_error("the scenario read twice differs");
         }},
        {"build", [&] { fcs::ClosedLoop loop(scenario, settings); }},
        {"fly+sink",
         [&] { fcs::fly(scenario, settings, [](const fcs::TraceRow&, const fcs::ControllerDiagnostics&) {}); }},
        {"trace",
         [&] {
           fcs::io::TraceCsvWriter trace(out_dir + "/trace.csv");
           const fcs::Flight f =
               fcs::fly(scenario, settings,
                        [&](const fcs::TraceRow& row, const fcs::ControllerDiagnostics&) { trace.write(row); });
           trace.close();
           fcs::io::write_metrics_json(out_dir + "/metrics.json", f.metrics, scenario.name);
         }},
        {"exec",
         [&] {
           run_process({fcs_sim, "--help"});
         }},
        {"process",
         [&] {
           run_process({fcs_sim, "--scenario", scenario_path, "--out", out_dir + "/process", "--quiet"});
         }},
    };
    for (const std::string& k : kinds) run.at(k)();  // warm-up: caches, page cache, ccache'd binaries
    for (int i = 0; i < repeats; ++i)
      for (const std::string& k : kinds) {
        const Cost c = cost_of(run.at(k));
        s[k].push_back(c.wall_s);
        cpu[k].push_back(c.cpu_s);
      }

    const double sim = median(s["simulation"]), sim_cpu = median(cpu["simulation"]);
    const double process = median(s["process"]), process_cpu = median(cpu["process"]);
    if (json) {
      std::printf("{\"scenario\": \"%s\", \"sim_s\": %.1f, \"repeats\": %d, \"kinds\": {", scenario.name.c_str(),
                  scenario.duration_s, repeats);
      for (std::size_t i = 0; i < kinds.size(); ++i) {
        const std::string& k = kinds[i];
        std::printf("%s\"%s\": {\"wall_ms\": %.3f, \"cpu_ms\": %.3f, \"wall_ratio\": %.3f, \"cpu_ratio\": %.3f}",
                    i ? ", " : "", k.c_str(), 1e3 * median(s[k]), 1e3 * median(cpu[k]), median(s[k]) / sim,
                    median(cpu[k]) / sim_cpu);
      }
      std::printf(
          "}, \"process_real_time_factor\": %.1f, \"process_cpu_real_time_factor\": %.1f, "
          "\"simulation_real_time_factor\": %.1f}\n",
          scenario.duration_s / process, scenario.duration_s / process_cpu, scenario.duration_s / sim);
      return 0;
    }
    std::printf("fcs-bench-sim: %s (%.1f s sim), %d repeats each, medians\n", scenario.name.c_str(),
                scenario.duration_s, repeats);
    std::printf("  %-11s %9s %9s %9s %9s\n", "kind", "wall_ms", "/ sim", "cpu_ms", "/ sim");
    for (const std::string& k : kinds)
      std::printf("  %-11s %9.3f %9.3f %9.3f %9.3f\n", k.c_str(), 1e3 * median(s[k]), median(s[k]) / sim,
                  1e3 * median(cpu[k]), median(cpu[k]) / sim_cpu);
    std::printf(
        "  whole process %.0fx real time by the wall, %.0fx by its CPU time (target >= 1000x); the simulation "
        "alone %.0fx. CPU outside the simulation: %.1f ms (trace.csv and metrics.json %.1f, exec and "
        "linking %.1f, load %.1f)\n",
        scenario.duration_s / process, scenario.duration_s / process_cpu, scenario.duration_s / sim,
        1e3 * (process_cpu - sim_cpu), 1e3 * (median(cpu["trace"]) - sim_cpu), 1e3 * median(cpu["exec"]),
        1e3 * median(cpu["load"]));
    return 0;
  } catch (const fcs::config::ConfigError& e) {
    std::fprintf(stderr, "fcs-bench-sim: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs-bench-sim: error: %s\n", e.what());
    return 1;
  } catch (...) {
    std::fprintf(stderr, "fcs-bench-sim: error: unknown exception\n");
    return 1;
  }
}
