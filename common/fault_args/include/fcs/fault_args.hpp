// A fault command as a person asks for it -- fcs-fault's inject/clear flags, fcs-bridge's client
// publish of fcs/fault_command -- and the one check both apply before anything goes on the bus: a
// known surface and fault type, the parameters the type needs, then validate_fault against the
// surface's limits (the check actuator_bank repeats when the command arrives).
#pragma once

#include "fcs/bus/types.hpp"
#include "fcs/fault.hpp"
#include "fcs/model.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace fcs::tools {

// Angles in degrees, times in seconds of sim time, as on fcs-fault's command line.
struct FaultArgs {
  std::string surface;
  std::string type;  // fault_type_name(): stuck, hardover, float, ...
  std::optional<double> angle_deg, factor, bias_deg, growth_deg, amplitude_deg, frequency_hz;
  std::string direction = "latched";  // hardover: latched | upper | lower
  std::string mode = "liquid";        // oscillation: liquid | solid
  bool direction_given = false;       // direction and mode were asked for (not the defaults): a type
  bool mode_given = false;            // that does not take them refuses them
  double at_s = 0.0;                  // activation sim time
  double duration_s = 0.0;            // 0: until cleared
};

// How a reason names a parameter: fcs-fault's flag ("--bias-deg") or a JSON field ("'bias_deg'").
enum class ArgNames { kFlags, kFields };

// What is wrong with a fault command, worded for the person who asked ("unknown surface 'x'").
class FaultArgsError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The fault spec of an inject, checked: throws FaultArgsError for an unknown type (listing the
// types), a parameter the type needs and lacks, one it does not take, a bad direction or mode, or
// validate_fault's reason.
FaultSpec build_fault_spec(const FaultArgs& args, const SurfaceLimits& limits, ArgNames names = ArgNames::kFlags);

// The fcs/fault_command injecting `args` (build_fault_spec on the surface's limits; the spec's id is
// command_id). Throws FaultArgsError, also for an unknown surface (listing the surfaces).
bus::FaultCommand inject_command(const FaultArgs& args, const std::array<SurfaceLimits, kSurfaces>& limits,
                                 std::uint64_t command_id, ArgNames names = ArgNames::kFlags);

// The commands clearing the faults of one surface, or of every surface with all (ids first_id,
// first_id + 1, ... in kSurfaceNames order). Throws FaultArgsError for an unknown surface.
std::vector<bus::FaultCommand> clear_commands(const std::string& surface, bool all, std::uint64_t first_id);

// A command id no earlier command of this host has used: the system clock in ns.
std::uint64_t new_command_id();

}  // namespace fcs::tools
