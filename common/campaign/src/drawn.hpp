// What sample.cpp and scenario_tree.cpp share: a drawn number where its setting lands, and a drawn
// fault as a scenario file writes it. Internal to fcs_campaign.
#pragma once

#include "fcs/campaign/campaign.hpp"
#include "fcs/campaign/sample.hpp"

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace fcs::campaign::detail {

// The number a setting gives its key, in the key's unit: x, -x, or x times the base scenario's.
double setting_value(const Campaign& c, const Setting& s, double x);

// Drawn fault k as an entry of a scenario's faults would say it: each key and its text, in the
// order drawn (those its type does not read left out), the id `campaign-fault-<k>` after the type.
std::vector<std::pair<std::string, std::string>> drawn_fault(const Campaign& c, const Sample& sample, std::size_t k);

}  // namespace fcs::campaign::detail
