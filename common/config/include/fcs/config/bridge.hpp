// config/bridge.yaml: the bounds and periods of fcs-bridge and the settings of its dashboard page,
// a file kind of the config schema (fcs-config check bridge FILE). fcs-bridge uses these as
// fcs::bridge::BridgeConfig (tools/fcs-bridge/include/fcs/bridge/config.hpp).
#pragma once

#include <cstddef>
#include <map>
#include <string>

namespace fcs::config {

// Every key is required in the file; zero until loaded.
struct DashboardConfig {
  double redraw_rate_hz = 0.0;
  double table_refresh_hz = 0.0;
  double history_s = 0.0;
  double line_gap_s = 0.0;
  double rate_window_s = 0.0;
  double status_alive_timeout_s = 0.0;
  std::size_t events_shown = 0;
};

struct BridgeConfig {
  std::string source_file;
  std::size_t bus_queue_max_samples = 0;
  std::size_t client_queue_max_messages = 0;
  std::size_t client_queue_max_bytes = 0;
  std::size_t socket_buffer_max_bytes = 0;
  std::size_t socket_send_buffer_bytes = 0;
  double dispatch_period_ms = 0.0;
  double time_period_ms = 0.0;
  double drop_status_period_ms = 0.0;
  double stall_report_ms = 0.0;  // the websocket thread this late (no CPU): the clients are told
  DashboardConfig dashboard;
};

// Loads and checks the file against the schema. Throws ConfigError naming the file, the key and
// what was expected.
BridgeConfig load_bridge_config(const std::string& path);

// The bridge config beside a services config (<its directory>/bridge.yaml).
std::string default_bridge_config_path(const std::string& services_config_path);

// The dashboard section as serverInfo metadata, as the file would write each key:
// "dashboard.redraw_rate_hz" -> "30", ...
std::map<std::string, std::string> dashboard_metadata(const DashboardConfig& d);

}  // namespace fcs::config
