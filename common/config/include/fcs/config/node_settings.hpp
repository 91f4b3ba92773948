// The nodes' settings (fcs/node/loop_node.hpp) from config/services.yaml: the one place they come
// from, for the services, fcs-sim, campaigns, benches and tests alike.
#pragma once

#include "fcs/config/services.hpp"
#include "fcs/node/loop_node.hpp"

#include <string>

namespace fcs::config {

node::NodeSettings node_settings(const ServicesConfig& config, bool standby_controller = false);
// Loads the services config that belongs to `scenario_path` (<dir>/../services.yaml, or
// `services_config_path` when given) and returns its node settings. Throws ConfigError.
node::NodeSettings node_settings_for(const std::string& scenario_path, const std::string& services_config_path = "");

}  // namespace fcs::config
