#include "fcs/units.hpp"

namespace fcs::units {

const std::vector<UnitSuffix>& unit_suffixes() {
  static const std::vector<UnitSuffix> all = {
      {"_s", "s", "seconds"},
      {"_ms", "ms", "milliseconds"},
      {"_hz", "Hz", "hertz"},
      {"_deg", "deg", "degrees"},
      {"_deg_s", "deg/s", "degrees per second"},
      {"_rad", "rad", "radians"},
      {"_rad_s", "rad/s", "radians per second"},
      {"_rad_s2", "rad/s^2", "radians per second squared"},
      {"_si", "SI", "SI units (rad, rad/s, s)"},
      {"_steps", "steps", "loop steps"},
  };
  return all;
}

std::string unit_of_name(const std::string& name) {
  const UnitSuffix* best = nullptr;
  for (const UnitSuffix& u : unit_suffixes()) {
    const bool ends =
        name.size() > u.suffix.size() && name.compare(name.size() - u.suffix.size(), u.suffix.size(), u.suffix) == 0;
    if (ends && (best == nullptr || u.suffix.size() > best->suffix.size())) best = &u;
  }
  return best == nullptr ? "" : best->unit;
}

}  // namespace fcs::units
