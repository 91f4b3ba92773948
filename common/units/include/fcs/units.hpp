// The units FCS names by suffix: a config key (`duration_s`, `rate_limit_deg_s`) or an IDL member
// (`fixed_position_rad`) announces its unit by the end of its name, the longest suffix winning.
#pragma once

#include <string>
#include <vector>

namespace fcs::units {

struct UnitSuffix {
  std::string suffix;  // "_deg_s"
  std::string unit;    // "deg/s"
  std::string what;    // "degrees per second"
};
const std::vector<UnitSuffix>& unit_suffixes();
// The unit `name` announces ("" when it ends in none of the suffixes, or is only a suffix).
std::string unit_of_name(const std::string& name);

}  // namespace fcs::units
