// One loop step as every consumer sees it: t, x, r, v, u, gamma (SPEC §2; the rows of trace.csv).
#pragma once

#include "fcs/types.hpp"

#include <cstdint>

namespace fcs {

struct TraceRow {
  std::int64_t step = 0;
  double t_s = 0.0;
  StateVector x = StateVector::Zero();
  AxisVector r = AxisVector::Zero();
  AxisVector v = AxisVector::Zero();
  SurfaceVector u = SurfaceVector::Zero();      // commanded deflections (allocator output)
  SurfaceVector gamma = SurfaceVector::Zero();  // actual deflections (actuator output)
};

// Sim time of step k. Every process computes it the same way so that lockstep runs agree bit for bit.
inline double step_time(std::int64_t step, double dt_s) { return static_cast<double>(step) * dt_s; }

}  // namespace fcs
