// config/bridge.yaml as fcs-bridge reads it: a file kind of the config schema, loaded by fcs_config
// (fcs/config/bridge.hpp) with the errors of every config file.
#pragma once

#include "fcs/config/bridge.hpp"

namespace fcs::bridge {

using config::BridgeConfig;
using config::dashboard_metadata;
using config::DashboardConfig;
using config::default_bridge_config_path;
using config::load_bridge_config;

}  // namespace fcs::bridge
