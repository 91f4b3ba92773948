#include "fcs/config/services.hpp"

#include "yaml_doc.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>

namespace fcs::config {

namespace {

namespace fs = std::filesystem;

using ServicesDoc = detail::YamlDoc;

}  // namespace

ServicesConfig load_services_config(const std::string& path) {
  const ServicesDoc d(path);
  const YAML::Node& root = d.root();
  d.only_keys(root, "",
              {"qos_profiles_file", "default_domain_id", "status_period_ms", "match_timeout_s",
               "lockstep_step_timeout_ms", "finish_timeout_ms", "final_status_ack_timeout_ms", "failsafe_hold_ms", "fault_ack_timeout_s", "rejection_log_limit",
               "input_gap_log_limit", "silence_confirm_ms", "surface_state_hold_after_ms", "realtime_fifo_priority",
               "sample_limits", "controller", "launch", "monitor"});

  ServicesConfig c;
  c.source_file = path;
  const fs::path qos = fs::path(path).parent_path() / d.string(root, "", "qos_profiles_file");
  const std::string qos_name = root["qos_profiles_file"].Scalar();
  if (!fs::exists(qos)) {
    d.fail_msg("qos_profiles_file", "expected an existing QoS profile file, got '" + qos_name + "' (" + qos.string() + ": no such file)");
  }
  if (!fs::is_regular_file(qos)) {
    d.fail_msg("qos_profiles_file",
               "expected an existing QoS profile file, got '" + qos_name + "' (" + qos.string() + ": not a regular file)");
  }
  c.qos_profiles_file = qos.lexically_normal().string();
  // DDS domain ids are 0..232 (the RTPS port mapping runs out above).
  c.default_domain_id = d.integer(root, "", "default_domain_id", 0, 232);
  c.status_period_ms = d.positive(root, "", "status_period_ms");
  c.match_timeout_s = d.positive(root, "", "match_timeout_s");
  c.lockstep_step_timeout_ms = d.positive(root, "", "lockstep_step_timeout_ms");
  c.finish_timeout_ms = d.positive(root, "", "finish_timeout_ms");
  c.final_status_ack_timeout_ms = d.positive(root, "", "final_status_ack_timeout_ms");
  c.failsafe_hold_ms = d.non_negative(root, "", "failsafe_hold_ms");
  c.fault_ack_timeout_s = d.positive(root, "", "fault_ack_timeout_s");
  c.rejection_log_limit = d.integer(root, "", "rejection_log_limit", 0, 1000000);
  c.input_gap_log_limit = d.integer(root, "", "input_gap_log_limit", 0, 1000000);
  c.silence_confirm_ms = d.non_negative(root, "", "silence_confirm_ms");
  c.surface_state_hold_after_ms = d.non_negative(root, "", "surface_state_hold_after_ms");
  // SCHED_FIFO priorities are 1..99 on Linux; 0 keeps the normal scheduler.
  c.realtime_fifo_priority = d.integer(root, "", "realtime_fifo_priority", 0, 99);

  const YAML::Node limits = d.mapping(root, "", "sample_limits");
  d.only_keys(limits, "sample_limits",
              {"angle_abs_max_rad", "rate_abs_max_rad_s", "angular_acceleration_abs_max_rad_s2"});
  c.limits.angle_abs_max_rad = d.positive(limits, "sample_limits", "angle_abs_max_rad");
  c.limits.rate_abs_max_rad_s = d.positive(limits, "sample_limits", "rate_abs_max_rad_s");
  c.limits.angular_acceleration_abs_max_rad_s2 =
      d.positive(limits, "sample_limits", "angular_acceleration_abs_max_rad_s2");

  const YAML::Node controller = d.mapping(root, "", "controller");
  d.only_keys(controller, "controller",
              {"ownership_strength_primary", "ownership_strength_standby", "weight_log_period_steps"});
  // DDS strengths are unsigned 32-bit; the loader's whole numbers stop at 1e6, plenty for two writers.
  c.controller.ownership_strength_primary = d.integer(controller, "controller", "ownership_strength_primary", 1);
  c.controller.ownership_strength_standby = d.integer(controller, "controller", "ownership_strength_standby", 1);
  if (!(c.controller.ownership_strength_primary > c.controller.ownership_strength_standby)) {
    d.fail_msg("controller.ownership_strength_primary",
               "must exceed controller.ownership_strength_standby (" +
                   std::to_string(c.controller.ownership_strength_standby) +
                   "), or the standby's commands would outrank the primary's");
  }
  c.controller.weight_log_period_steps = d.integer(controller, "controller", "weight_log_period_steps", 1);

  const YAML::Node launch = d.mapping(root, "", "launch");
  d.only_keys(launch, "launch", {"exit_timeout_s", "stop_timeout_s"});
  c.launch.exit_timeout_s = d.positive(launch, "launch", "exit_timeout_s");
  c.launch.stop_timeout_s = d.positive(launch, "launch", "stop_timeout_s");
  if (!(c.launch.stop_timeout_s * 1e3 > c.final_status_ack_timeout_ms)) {
    d.fail_msg("launch.stop_timeout_s", "must exceed final_status_ack_timeout_ms, or services are killed while saying goodbye");
  }
  if (root["monitor"].IsDefined()) {
    const YAML::Node monitor = d.mapping(root, "", "monitor");
    d.only_keys(monitor, "monitor", {"discovery_s", "refresh_period_ms"});
    c.monitor.discovery_s = d.positive(monitor, "monitor", "discovery_s");
    c.monitor.refresh_period_ms = d.positive(monitor, "monitor", "refresh_period_ms");
  }
  return c;
}

std::string default_services_config_path(const std::string& scenario_path) {
  // Absolute first: for a bare file name ("paper-none.yaml") the parent of the parent is still "".
  const fs::path scenario = fs::absolute(scenario_path);
  return (scenario.parent_path().parent_path() / "services.yaml").lexically_normal().string();
}

}  // namespace fcs::config
