// A parameter_changes entry's value as its key takes it (parameters.cpp, for the scenario loader).
// Internal to fcs_config.
#pragma once

#include "fcs/parameters.hpp"

#include <yaml-cpp/yaml.h>

#include <string>

namespace fcs::config {

// Throws ConfigError naming the key: unknown, not tunable, or a value not of its type.
TunableValue tunable_value_of_yaml(const std::string& key, const YAML::Node& node);
// Why `key` names no tunable key ("" when it does): unknown, not tunable, one entry of a list.
std::string tunable_key_problem(const std::string& key);

}  // namespace fcs::config
