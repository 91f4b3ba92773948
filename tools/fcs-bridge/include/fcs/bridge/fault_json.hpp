// A client's fcs/fault_command in JSON (docs/BRIDGE.md) -> the IDL FaultCommands to publish, checked
// exactly as fcs-fault checks its flags (tools/fault-args). The fields are fcs-fault's:
//   {"surface": "left_elevon", "type": "stuck", "angle_deg": 3, "at_s": 2, "duration_s": 0}
//   {"surface": "left_elevon", "type": "none"}      clears the surface's faults ("all": every surface)
#pragma once

#include "fcs/bus/types.hpp"
#include "fcs/fault_args.hpp"
#include "fcs/idl/fcs.h"
#include "fcs/model.hpp"

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

namespace fcs::bridge {

// Throws tools::FaultArgsError naming what is wrong: not a JSON object, an unknown or mistyped
// field, an unknown surface or type, a missing parameter, or validate_fault's reason.
std::vector<bus::FaultCommand> fault_commands_of_json(std::string_view text,
                                                      const std::array<SurfaceLimits, kSurfaces>& limits,
                                                      std::uint64_t command_id);

}  // namespace fcs::bridge
