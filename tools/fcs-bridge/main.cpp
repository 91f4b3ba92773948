// fcs-bridge: the FCS bus, live, for Foxglove (ws://ADDRESS:PORT, Foxglove WebSocket protocol v1) and for
// its own dashboard page (http://ADDRESS:PORT/, web/dashboard). docs/BRIDGE.md.
//
//   fcs-bridge [--domain N] [--port 8765] [--address 127.0.0.1] [--allow-fault-commands]
//              [--allow-parameter-changes] [--overlay TRACE] [--run ID] [--scenario FILE]
//              [--services-config FILE] [--bridge-config FILE] [--web-root DIR]
//
// One channel per FCS topic (encoding cdr, schema omgidl = idl/fcs.idl, as fcs-record writes them),
// each sample's CDR bytes forwarded unchanged and stamped with the run's sim time (the `time`
// capability). Client publish of fcs/fault_command (JSON) only with --allow-fault-commands, of
// fcs/parameter_request (JSON) only with --allow-parameter-changes. --overlay serves a trace.csv
// (fcs-refly's or fcs-sim's) at /overlay/trace.csv, which the dashboard draws over the run.
// Exit status: 0 stopped by SIGINT/SIGTERM; 1 cannot serve (address in use, DDS); 2 bad arguments,
// config, scenario or web root.
#include "bus.hpp"
#include "server.hpp"

#include "fcs/bridge/config.hpp"
#include "fcs/bridge/core.hpp"
#include "fcs/bridge/samples.hpp"
#include "fcs/bridge/static_files.hpp"
#include "fcs/cli.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/recording/topics.hpp"

#include <CLI/CLI.hpp>
#include <arpa/inet.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

namespace {

// Where the dashboard finds --overlay's trace (serverInfo's fcs.overlay names the file it came from).
constexpr const char* kOverlayResource = "/overlay/trace.csv";

bool is_ip_address(const std::string& text) {
  in6_addr v6{};
  in_addr v4{};
  return ::inet_pton(AF_INET, text.c_str(), &v4) == 1 || ::inet_pton(AF_INET6, text.c_str(), &v6) == 1;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace fcs::bridge;
  CLI::App app{"fcs-bridge: the FCS bus for Foxglove (WebSocket protocol v1) and the dashboard page"};
  int domain = -1;
  int port = 8765;
  std::string address = "127.0.0.1";
  bool allow_faults = false;
  bool allow_parameters = false;
  std::string overlay;
  std::string scenario_path = FCS_DEFAULT_SCENARIO;
  std::string services_config;
  std::string bridge_config;
  std::string web_root = FCS_DEFAULT_WEB_ROOT;
  fcs::dds::ParticipantOptions participant =
      fcs::dds::participant_options("fcs-bridge", 0, fcs::dds::Role::kObserver, fcs::dds::kAnyRun);
  participant.identity = "bridge";  // its enclave in a keystore, unless --identity
  fcs::dds::add_network_options(app, participant, true);
  app.add_option("--domain", domain, "DDS domain id (default: default_domain_id of the services config)")
      ->check(CLI::Range(0, 232));
  app.add_option("--port", port, "TCP port of the WebSocket server and the page (0: any free port)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app.add_option("--address", address, "address to listen on")->capture_default_str();
  app.add_flag("--allow-fault-commands", allow_faults,
               "let clients publish fcs/fault_command (JSON, checked as fcs-fault checks its flags)");
  app.add_flag("--allow-parameter-changes", allow_parameters,
               "let clients publish fcs/parameter_request (JSON, checked against the schema as fcs-param set checks)");
  app.add_option("--overlay", overlay,
                 "a trace.csv (fcs-refly's, fcs-sim's), or the directory holding it, that the dashboard draws over "
                 "the run");
  app.add_option("--scenario", scenario_path, "scenario YAML giving the surfaces' limits (fault commands)");
  app.add_option("--services-config", services_config,
                 "services config (default: services.yaml beside the scenario's presets)");
  app.add_option("--bridge-config", bridge_config, "bridge config (default: bridge.yaml beside the services config)");
  app.add_option("--web-root", web_root, "the dashboard page's files")->capture_default_str();
  if (const auto code = fcs::tools::parse_command_line(app, argc, argv, "fcs-bridge")) return *code;

  CoreOptions options;
  std::unique_ptr<StaticFiles> files;
  try {
    options.limits = fcs::config::load_scenario(scenario_path).aircraft.limits;
    if (services_config.empty()) services_config = fcs::config::default_services_config_path(scenario_path);
    if (bridge_config.empty()) bridge_config = default_bridge_config_path(services_config);
    options.config = load_bridge_config(bridge_config);
    fcs::recording::join_bus_config(services_config, domain);
    fcs::dds::check_participant_options(participant);
    participant.domain_id = domain;
    files = std::make_unique<StaticFiles>(web_root);
    if (!overlay.empty()) {
      std::string trace = overlay;
      if (std::error_code ec; std::filesystem::is_directory(overlay, ec)) trace = overlay + "/trace.csv";
      files->add_file(kOverlayResource, trace);
      options.metadata["fcs.overlay"] = trace;
    }
    if (!is_ip_address(address)) throw std::invalid_argument("--address '" + address + "': not an IP address");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs-bridge: %s\n", fcs::tools::with_scenario_hint(e.what(), scenario_path).c_str());
    return 2;
  }
  options.allow_fault_commands = allow_faults;
  options.allow_parameter_changes = allow_parameters;
  options.metadata["fcs.domain"] = std::to_string(domain);
  try {
    BridgeCore core(options);
    SharedDropOldestQueue<BusSample> queue(options.config.bus_queue_max_samples);
    std::unique_ptr<Bus> bus;
    Server::Writers writers;
    writers.fault = [&bus](const fcs::bus::FaultCommand& c, std::string& why) {
      return bus != nullptr && bus->write_fault_command(encode_fault_command(c), why);
    };
    writers.parameter = [&bus](const fcs::bus::ParameterRequest& r, std::string& why) {
      return bus != nullptr && bus->write_parameter_request(encode_parameter_request(r), why);
    };
    Server server(options.config, core, *files, queue, writers);
    const std::uint16_t bound = server.listen(address, static_cast<std::uint16_t>(port));
    bus = std::make_unique<Bus>(participant, queue, allow_faults, allow_parameters);
    std::fprintf(stderr,
                 "fcs-bridge: serving ws://%s:%u (Foxglove) and http://%s:%u/ (dashboard) for domain %d; fault "
                 "commands %s; parameter changes %s%s%s\n",
                 address.c_str(), bound, address.c_str(), bound, domain, allow_faults ? "allowed" : "off",
                 allow_parameters ? "allowed" : "off", overlay.empty() ? "" : "; overlay ",
                 options.metadata.count("fcs.overlay") ? options.metadata["fcs.overlay"].c_str() : "");
    server.run();
    const std::string lost = bus->dds_losses();
    bus.reset();
    std::string missing;
    for (const auto& [topic, n] : core.missing_steps())
      missing += (missing.empty() ? "" : ", ") + topic + " " + std::to_string(n);
    std::fprintf(stderr,
                 "fcs-bridge: stopped; %llu bus samples dropped before reaching the clients; loop steps that never "
                 "reached the bridge: %s; lost by DDS: %s; %llu stalls (no CPU, longest %.0f ms); %llu late samples "
                 "of forgotten runs not forwarded\n",
                 static_cast<unsigned long long>(queue.dropped()), missing.empty() ? "none" : missing.c_str(),
                 lost.empty() ? "none" : lost.c_str(), static_cast<unsigned long long>(core.stalls()),
                 core.longest_stall_ms(), static_cast<unsigned long long>(core.late_of_forgotten_runs()));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fcs-bridge: %s\n", e.what());
    return 1;
  }
}
