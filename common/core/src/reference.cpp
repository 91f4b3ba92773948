#include "fcs/reference.hpp"

namespace fcs {

AxisVector ReferenceProfile::evaluate(double t_s) const {
  AxisVector r = AxisVector::Zero();
  for (const ReferenceStep& s : steps_) {
    if (t_s >= s.start_s && t_s < s.end_s) r[s.axis] += s.value;
  }
  return r;
}

}  // namespace fcs
