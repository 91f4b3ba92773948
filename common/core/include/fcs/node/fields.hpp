// The numeric fields of the loop samples that fdir's watches may read, named by their leaf paths in
// idl/fcs.idl ("x[0]", "residual_rad[2]", as fcs_dictionary.json lists them; a test holds the two
// equal). Booleans read 0 or 1. The adapter's own fields (publish_time_ns) are not watchable.
#pragma once

#include "fcs/node/samples.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace fcs::node {

// The samples of one step a watch table reads; a null pointer: no sample of that topic yet.
struct WatchedStep {
  const StateSample* aircraft_state = nullptr;
  const SurfaceStateSample* surface_state = nullptr;
  const SurfaceDiagnosisSample* surface_diagnosis = nullptr;
};

// fcs/aircraft_state, fcs/surface_state, fcs/surface_diagnosis.
const std::vector<std::string_view>& watchable_topics();
// The watchable leaf paths of a watchable topic, in the IDL's order; empty for any other topic.
const std::vector<std::string>& watchable_fields(std::string_view topic_name);
// The index of `path` among watchable_fields(topic_name), or -1.
int watchable_field_index(std::string_view topic_name, std::string_view path);
// The field's value in its topic's sample of `step` (the caller checks that sample is there).
double watched_value(const WatchedStep& step, std::string_view topic_name, int field_index);

}  // namespace fcs::node
