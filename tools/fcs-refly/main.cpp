// fcs-refly: re-fly a recorded run in process, as it was or with changes, and compare it with the
// recording.
//
//   fcs-refly RECORDING.mcap --out DIR [--scenario FILE] [--set KEY=VALUE ...] [--controller NAME]
//             [--allocator NAME] [--no-plots]
//
// The run is rebuilt from the recording: its scenario (the recording's run manifest, materialized
// into DIR/run-config; --scenario FILE instead flies FILE with the presets and services config of its
// config tree, copied there), the fault commands at the steps
// they took effect (fcs/fault_command, echoed by fcs/surface_health) and the parameter changes at the
// steps they were in force from (fcs/parameter_ack), as the scenario's own `faults:` and
// `parameter_changes:` entries (DIR/run-config/scenarios/<name>-refly.yaml, which fcs-sim flies
// the same way). --set KEY=VALUE (a tunable key, docs/PARAMETERS.md; in force from step 0),
// --controller and --allocator (preset names) change the re-flight. It is flown with the nodes
// fcs-sim and the services run, and writes DIR/trace.csv and DIR/metrics.json as fcs-sim does,
// the recorded flight as DIR/recorded/trace.csv and metrics.json, DIR/comparison.json and
// DIR/comparison.md (the metrics side by side, the first step where the flights part: bit for bit
// for a lockstep recording, beyond refly.part_*_tolerance_* of services.yaml otherwise) and, with
// tools/fcs-plot and matplotlib, overlay plots of alpha, beta, p and the surfaces in DIR/plots.
// Exit status: 0 re-flown (and, without a what-if, the flights did not part); 4 re-flown as it was,
// but the flights part; 1 cannot read the recording or write DIR; 2 usage (a bad --set key or
// value, an unknown preset, a recording without a usable run manifest and no --scenario).
#include "fcs/cli.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/recorded/refly.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  CLI::App app{
      "fcs-refly: re-fly a recorded run in process (as it was, or with --set, --controller, --allocator) "
      "and compare it with the recording"};
  fcs::recorded::ReflyOptions o;
  std::string scenario;
  std::vector<std::string> sets;
  bool no_plots = false;
  app.add_option("RECORDING", o.recording, "MCAP recording of the run (fcs-record, deploy/launch.sh --record)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out", o.out_dir, "output directory (created)")->required();
  app.add_option("--scenario", scenario,
                 "fly this scenario (its config tree gives the presets) instead of the recording's own (its run "
                 "manifest)");
  app.add_option("--set", sets, "KEY=VALUE: a tunable key (docs/PARAMETERS.md) in force from step 0; repeatable");
  app.add_option("--controller", o.what_if.controller, "fly this controller preset instead of the run's");
  app.add_option("--allocator", o.what_if.allocator, "fly this allocator preset instead of the run's");
  app.add_flag("--no-plots", no_plots, "do not draw DIR/plots");
  if (const auto code = fcs::tools::parse_command_line(app, argc, argv, "fcs-refly")) return *code;
  if (!scenario.empty()) o.scenario = scenario;
  o.plots = !no_plots;

  try {
    for (const std::string& s : sets) {
      const auto eq = s.find('=');
      if (eq == std::string::npos || eq == 0) throw fcs::recorded::ReflyUsage("--set takes KEY=VALUE, got '" + s + "'");
      o.what_if.sets.emplace_back(s.substr(0, eq), s.substr(eq + 1));
      fcs::recorded::checked_setting(o.what_if.sets.back().first, o.what_if.sets.back().second);
    }
    const fcs::recorded::ReflyResult r = fcs::recorded::refly(o);
    std::printf("fcs-refly: %s re-flown from %s\n", o.recording.c_str(), r.scenario_file.c_str());
    for (const std::string& n : r.notes) std::printf("  note: %s\n", n.c_str());
    std::printf(
        "  rms error   alpha %.4f -> %.4f deg   beta %.4f -> %.4f deg   p %.4f -> %.4f deg/s "
        "(recorded -> re-flown)\n",
        r.recorded.rms_alpha_deg, r.reflown.rms_alpha_deg, r.recorded.rms_beta_deg, r.reflown.rms_beta_deg,
        r.recorded.rms_p_deg_s, r.reflown.rms_p_deg_s);
    if (r.parting.first_step)
      std::printf("  the flights part at step %lld: %s (%s)\n", static_cast<long long>(*r.parting.first_step),
                  r.parting.first_what.c_str(), r.parting.bitwise ? "bit for bit" : "beyond the tolerances");
    else
      std::printf("  the flights do not part over %lld steps (%s)\n", static_cast<long long>(r.parting.compared_steps),
                  r.parting.bitwise ? "bit for bit" : "within the tolerances");
    std::printf("  plots %s\n  wrote %s/trace.csv, metrics.json, comparison.md, comparison.json\n", r.plots.c_str(),
                o.out_dir.c_str());
    return r.parting.first_step && !o.what_if.any() ? 4 : 0;
  } catch (const fcs::recorded::ReflyUsage& e) {
    std::fprintf(stderr, "fcs-refly: %s\n", e.what());
    return 2;
  } catch (const fcs::config::ConfigError& e) {
    std::fprintf(stderr, "fcs-refly: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs-refly: %s\n", e.what());
    return 1;
  }
}
