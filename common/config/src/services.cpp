#include "fcs/config/services.hpp"

#include "validate.hpp"
#include "yaml_doc.hpp"

#include <filesystem>
#include <string>

namespace fcs::config {

namespace {

namespace fs = std::filesystem;

using detail::Values;

// qos_profiles_file, resolved against the directory of the services file; it must exist.
std::string qos_profiles_file(const Values& v, const std::string& path) {
  const std::string qos_name = v.text("qos_profiles_file");
  const fs::path qos = fs::path(path).parent_path() / qos_name;
  if (!fs::exists(qos)) {
    v.doc().fail_msg("qos_profiles_file", "expected an existing QoS profile file, got '" + qos_name + "' (" +
                                              qos.string() + ": no such file)");
  }
  if (!fs::is_regular_file(qos)) {
    v.doc().fail_msg("qos_profiles_file", "expected an existing QoS profile file, got '" + qos_name + "' (" +
                                              qos.string() + ": not a regular file)");
  }
  return qos.lexically_normal().string();
}

ControllerRedundancy controller_redundancy(const Values& v) {
  ControllerRedundancy c;
  c.ownership_strength_primary = v.integer("controller.ownership_strength_primary");
  c.ownership_strength_standby = v.integer("controller.ownership_strength_standby");
  if (!(c.ownership_strength_primary > c.ownership_strength_standby)) {
    v.doc().fail_msg("controller.ownership_strength_primary",
                     "must exceed controller.ownership_strength_standby (" +
                         std::to_string(c.ownership_strength_standby) +
                         "), or the standby's commands would outrank the primary's");
  }
  c.weight_log_period_steps = v.integer("controller.weight_log_period_steps");
  return c;
}

}  // namespace

ServicesConfig load_services_config(const std::string& path) {
  const detail::YamlDoc d(path);
  const Values v = detail::validate(d, schema::file_schema(schema::FileKind::kServices));
  ServicesConfig c;
  c.source_file = path;
  c.qos_profiles_file = qos_profiles_file(v, path);
  c.default_domain_id = v.integer("default_domain_id");
  c.status_period_ms = v.number("status_period_ms");
  c.match_timeout_s = v.number("match_timeout_s");
  c.lockstep_step_timeout_ms = v.number("lockstep_step_timeout_ms");
  c.finish_timeout_ms = v.number("finish_timeout_ms");
  c.final_status_ack_timeout_ms = v.number("final_status_ack_timeout_ms");
  c.failsafe_hold_ms = v.number("failsafe_hold_ms");
  c.fault_ack_timeout_s = v.number("fault_ack_timeout_s");
  c.fault_settle_ms = v.number("fault_settle_ms");
  c.fault_delivery_timeout_ms = v.number("fault_delivery_timeout_ms");
  c.rejection_log_limit = v.integer("rejection_log_limit");
  c.input_gap_log_limit = v.integer("input_gap_log_limit");
  c.input_gap_event_limit = v.integer("input_gap_event_limit");
  c.silence_confirm_ms = v.number("silence_confirm_ms");
  c.surface_state_hold_after_ms = v.number("surface_state_hold_after_ms");
  c.realtime_fifo_priority = v.integer("realtime_fifo_priority");
  c.limits.angle_abs_max_rad = v.number("sample_limits.angle_abs_max_rad");
  c.limits.rate_abs_max_rad_s = v.number("sample_limits.rate_abs_max_rad_s");
  c.limits.angular_acceleration_abs_max_rad_s2 = v.number("sample_limits.angular_acceleration_abs_max_rad_s2");
  c.controller = controller_redundancy(v);
  c.launch.exit_timeout_s = v.number("launch.exit_timeout_s");
  c.launch.stop_timeout_s = v.number("launch.stop_timeout_s");
  c.launch.discovery_server_start_timeout_s = v.number("launch.discovery_server_start_timeout_s");
  c.launch.restart_limit = v.integer("launch.restart_limit");
  c.launch.restart_backoff_ms = v.number("launch.restart_backoff_ms");
  c.launch.waiting_report_period_s = v.integer("launch.waiting_report_period_s");
  if (!(c.launch.stop_timeout_s * 1e3 > c.final_status_ack_timeout_ms)) {
    v.doc().fail_msg("launch.stop_timeout_s",
                     "must exceed final_status_ack_timeout_ms, or services are killed while saying goodbye");
  }
  // Absent section: the schema's defaults.
  c.monitor.discovery_s = v.number("monitor.discovery_s");
  c.monitor.refresh_period_ms = v.number("monitor.refresh_period_ms");
  c.monitor.events_shown = v.integer("monitor.events_shown");
  c.monitor.stale_after_ms = v.number("monitor.stale_after_ms");
  return c;
}

std::string default_services_config_path(const std::string& scenario_path) {
  // Absolute first: for a bare file name ("paper-none.yaml") the parent of the parent is still "".
  const fs::path scenario = fs::absolute(scenario_path);
  return (scenario.parent_path().parent_path() / "services.yaml").lexically_normal().string();
}

}  // namespace fcs::config
