// Loads scenario YAML (config/scenarios/*.yaml) and the presets it names into plain structs,
// validating as it goes. Every error names the file, the key and what was expected.
#pragma once

#include "fcs/scenario.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace fcs::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads a scenario file. Presets it names (aircraft, actuator, allocator, controller) are resolved
// as <dir of scenario>/../<kind>/<name>.yaml, where kind is aircraft, actuators, allocators,
// controllers. Throws ConfigError.
Scenario load_scenario(const std::string& path);
// The same load, and every file it read: the scenario first, then each preset (and the presets those
// name) in the order the loader opened them, each once, each path as the loader opened it.
Scenario load_scenario(const std::string& path, std::vector<std::string>& files_read);

// Loaders for the individual preset files (each throws ConfigError).
AircraftModel load_aircraft(const std::string& path);
ActuatorPreset load_actuator_preset(const std::string& path);
AllocatorConfig load_allocator(const std::string& path);
ControllerConfig load_controller(const std::string& path);
// config/fdir/<name>.yaml (its response allocator resolved as <dir>/../allocators/<name>.yaml).
FdirConfig load_fdir(const std::string& path);

}  // namespace fcs::config
