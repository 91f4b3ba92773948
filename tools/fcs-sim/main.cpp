// fcs-sim: the whole closed loop in one process.
//   scenario.yaml -> fly (guidance -> controller -> allocator -> actuator_bank -> plant) -> trace.csv,
//   metrics.json; the nodes run with the services' settings (config/services.yaml), as the processes do.
#include "fcs/cli.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/config/node_settings.hpp"
#include "fcs/io/metrics_json.hpp"
#include "fcs/io/trace_csv.hpp"
#include "fcs/loop/fly.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"fcs-sim: runs an FCS scenario in one process and writes DIR/trace.csv and DIR/metrics.json"};
  std::string scenario_path, out_dir, services_config;
  bool quiet = false;
  app.add_option("--scenario", scenario_path, "scenario YAML (e.g. config/scenarios/paper-deadzone.yaml)")->required();
  app.add_option("--services-config", services_config,
                 "services config the nodes take their settings from (default: <scenario dir>/../services.yaml)");
  app.add_option("--out", out_dir, "output directory (created if missing)")->required();
  app.add_flag("--quiet", quiet, "print nothing on success");
  if (const auto code = fcs::tools::parse_command_line(app, argc, argv, "fcs-sim")) return *code;

  try {
    const fcs::Scenario scenario = fcs::config::load_scenario(scenario_path);
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    if (ec) throw std::runtime_error("cannot create output directory " + out_dir + ": " + ec.message());

    const fcs::node::NodeSettings settings = fcs::config::node_settings_for(scenario_path, services_config);

    const auto wall_start = std::chrono::steady_clock::now();
    fcs::io::TraceCsvWriter trace(out_dir + "/trace.csv");
    const fcs::Flight flight = fcs::fly(
        scenario, settings, [&](const fcs::TraceRow& row, const fcs::ControllerDiagnostics&) { trace.write(row); });
    trace.close();
    const fcs::RunMetrics& m = flight.metrics;
    fcs::io::write_metrics_json(out_dir + "/metrics.json", m, scenario.name);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

    if (!quiet) {
      std::printf("%s: %lld steps (%.1f s sim) in %.3f s wall (%.0fx real time)\n", scenario.name.c_str(),
                  static_cast<long long>(m.steps), scenario.duration_s, wall_s, scenario.duration_s / wall_s);
      std::printf("  rms error   alpha %.4f deg   beta %.4f deg   p %.4f deg/s\n", m.rms_alpha_deg, m.rms_beta_deg,
                  m.rms_p_deg_s);
      std::printf("  max |error| alpha %.4f deg   beta %.4f deg   p %.4f deg/s\n", m.max_abs_alpha_deg,
                  m.max_abs_beta_deg, m.max_abs_p_deg_s);
      double tv = 0.0;
      for (double v : m.total_variation_deg) tv += v;
      std::printf("  total variation %.1f deg (all surfaces), allocation error rms %.4f rad/s^2\n", tv,
                  m.allocation_error_rms);
      for (const fcs::node::EventRecord& e : flight.events) {
        std::printf("  event %s %s %s: %s\n", fcs::event_name(e.id), fcs::severity_name(e.severity), e.source.c_str(),
                    e.text.c_str());
      }
      if (m.fdir) {
        std::printf("  fdir: %zu detections, %zu false alarms, %zu missed\n", m.fdir->detections.size(),
                    m.fdir->false_alarms.size(), m.fdir->missed.size());
      }
      std::printf("  wrote %s/trace.csv and %s/metrics.json\n", out_dir.c_str(), out_dir.c_str());
    }
    return m.bounded ? 0 : 1;
  } catch (const fcs::config::ConfigError& e) {
    std::fprintf(stderr, "fcs-sim: %s\n", fcs::tools::with_scenario_hint(e.what(), scenario_path).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs-sim: error: %s\n", e.what());
    return 1;
  }
}
