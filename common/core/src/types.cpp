#include "fcs/types.hpp"

namespace fcs {

int surface_index(std::string_view name) {
  for (std::size_t i = 0; i < kSurfaceNames.size(); ++i) {
    if (kSurfaceNames[i] == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace fcs
