// The numeric fields of the loop samples that fdir's watches may read, named by their leaf paths in
// idl/fcs.idl ("x[0]", "residual_rad[2]", as fcs_dictionary.json lists them): the generated field
// tables of fcs/bus/types.hpp. Booleans read 0 or 1, enums their index. Wall-clock stamps (unit ns,
// the transport's publish_time_ns) and strings are not watchable: they differ from run to run.
#pragma once

#include "fcs/bus/types.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace fcs::node {

// The samples of one step a watch table reads; a null pointer: no sample of that topic yet.
struct WatchedStep {
  const bus::AircraftState* aircraft_state = nullptr;
  const bus::SurfaceState* surface_state = nullptr;
  const bus::SurfaceDiagnosis* surface_diagnosis = nullptr;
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
