// Run-time parameters on the config schema: the keys the tables mark tunable (Key::tunable), named
// by their path in the scenario's config tree, checked against the key's type, unit and range, then
// against the run (its presets, the key's `when`, its list entry, the component it tunes), and set as
// the loader reads them from a file. load_scenario attaches parameter_schema() to every scenario it
// loads (Scenario::parameters), which is how the nodes reach it (fcs/parameters.hpp).
#pragma once

#include "fcs/parameters.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fcs::config {

// The schema's tunable keys as fcs/parameters.hpp's ParameterSchema.
std::shared_ptr<const ParameterSchema> parameter_schema();

// A key's facts from the schema alone (type, unit, range, meaning; owner: by the part of the tree it is
// in); nullopt when the config tree has no such key. Tunable or not.
std::optional<TunableKey> schema_key(const std::string& key);
// KEY's value as a person writes it ("2.5", "[1, 2, 1, 1, 1]" or "1,2,1,1,1", "wls"), in the key's
// type, with the key's unit. Throws ConfigError naming the key: unknown, not tunable, or text that is
// not of its type.
TunableValue tunable_value_of_text(const std::string& key, const std::string& text);
// What every run refuses of `key` = `v` ("" when no run need refuse it): an unknown or untunable key,
// another type or unit, a number outside the key's range. The run's own checks (ParameterSchema::check)
// include these.
std::string check_tunable(const std::string& key, const TunableValue& v);
// The preset directories of the config tree ("allocators") a run-time change can pick a preset from
// (the tunable preset keys): a recording attaches all of their files, whichever the run picks.
std::vector<std::string> tunable_preset_dirs();

}  // namespace fcs::config
