#include "fcs/config/services.hpp"

#include "binding.hpp"
#include "validate.hpp"
#include "yaml_doc.hpp"

#include <filesystem>
#include <string>

namespace fcs::config {

ServicesConfig load_services_config(const std::string& path) {
  const detail::YamlDoc d(path);
  const detail::Values v = detail::validate(d, schema::file_schema(schema::FileKind::kServices));
  ServicesConfig c = detail::read_as<ServicesConfig>(v);
  c.source_file = path;
  const ControllerRedundancy& r = c.controller;
  if (!(r.ownership_strength_primary > r.ownership_strength_standby)) {
    d.fail_msg("controller.ownership_strength_primary", "must exceed controller.ownership_strength_standby (" +
                                                            std::to_string(r.ownership_strength_standby) +
                                                            "), or the standby's commands would outrank the primary's");
  }
  if (!(c.launch.stop_timeout_s * 1e3 > c.final_status_ack_timeout_ms)) {
    d.fail_msg("launch.stop_timeout_s",
               "must exceed final_status_ack_timeout_ms, or services are killed while saying goodbye");
  }
  return c;
}

std::string default_services_config_path(const std::string& scenario_path) {
  // Absolute first: for a bare file name ("paper-none.yaml") the parent of the parent is still "".
  const std::filesystem::path scenario = std::filesystem::absolute(scenario_path);
  return (scenario.parent_path().parent_path() / "services.yaml").lexically_normal().string();
}

}  // namespace fcs::config
