#include "fcs/config/node_settings.hpp"

namespace fcs::config {

node::NodeSettings node_settings(const ServicesConfig& c, bool standby_controller) {
  node::NodeSettings s;
  s.match_timeout_s = c.match_timeout_s;
  s.lockstep_step_timeout_ms = c.lockstep_step_timeout_ms;
  s.finish_timeout_ms = c.finish_timeout_ms;
  s.failsafe_hold_ms = c.failsafe_hold_ms;
  s.surface_state_hold_after_ms = c.surface_state_hold_after_ms;
  s.input_gap_log_limit = c.input_gap_log_limit;
  s.input_gap_event_limit = c.input_gap_event_limit;
  s.weight_log_period_steps = c.controller.weight_log_period_steps;
  s.quantile_relative_error = c.statistics.quantile_relative_error;
  s.latency_window_steps = c.statistics.latency_window_steps;
  s.standby_controller = standby_controller;
  return s;
}

node::NodeSettings node_settings_for(const std::string& scenario_path, const std::string& services_config_path) {
  const std::string path =
      services_config_path.empty() ? default_services_config_path(scenario_path) : services_config_path;
  return node_settings(load_services_config(path));
}

}  // namespace fcs::config
