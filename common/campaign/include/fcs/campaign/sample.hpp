// One run's draw of every dispersed parameter, and the scenario it makes of the base scenario.
#pragma once

#include "fcs/campaign/campaign.hpp"
#include "fcs/scenario.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace fcs::campaign {

struct Sample {
  std::uint64_t seed = 0;
  std::int64_t run = 0;
  std::vector<Value> values;  // one per Campaign::parameters
};

// Run `run`'s parameters: each drawn from its own stream keyed by (seed, run, parameter name) alone.
// Fault fields the drawn fault type does not read are none.
Sample draw_sample(const Campaign& c, std::uint64_t seed, std::int64_t run);

// The scenario run `sample` flies with variant `variant`: the base scenario, the campaign's duration,
// the variant's presets, the dispersed values and the drawn faults (after the base scenario's). Values
// land as the config loader would read them from the files write_scenario_tree() writes (degrees
// times kRadPerDeg, scales multiplied out), so that loading those files gives this scenario exactly.
// Throws std::invalid_argument when the core refuses a drawn fault (validate_fault).
Scenario scenario_for(const Campaign& c, const Sample& sample, std::size_t variant);

// "deadzone-run-000017-baseline": the scenario's name and its file's stem.
std::string run_scenario_name(const Campaign& c, std::int64_t run, std::size_t variant);
// "run-000017"
std::string run_label(std::int64_t run);

// The text of a number that reads back as the same double (std::to_chars, shortest).
std::string format_number(double v);
// runs.csv text of a value: the number (shortest exact), the name, or empty.
std::string format_value(const Value& v);

}  // namespace fcs::campaign
