// A run of a campaign as a self-contained config tree, so that fcs-sim and deploy/launch.sh re-fly it:
//   DIR/scenarios/<campaign>-run-NNNNNN-<variant>.yaml   the base scenario with the run's values and faults
//   DIR/aircraft/<name>.yaml, DIR/actuators/<name>.yaml  the base presets with the run's dispersed values
//   DIR/controllers/<name>.yaml, DIR/allocators/<name>.yaml  the variant's presets, copied
//   DIR/fdir/<name>.yaml                                  its fdir preset (and the allocators it names)
//   DIR/services.yaml and its QoS profile file            copied when the campaign's config has them
// Every value is written shortest-exact in the unit of its key, so loading the tree gives
// scenario_for(c, sample, variant) bit for bit.
#pragma once

#include "fcs/campaign/campaign.hpp"
#include "fcs/campaign/sample.hpp"

#include <string>

namespace fcs::campaign {

// Writes the tree under dir (created) and returns the scenario file's path. Throws std::runtime_error.
std::string write_scenario_tree(const Campaign& c, const Sample& sample, std::size_t variant, const std::string& dir);

}  // namespace fcs::campaign
