// Run metrics (SPEC §10), accumulated one trace row at a time.
#pragma once

#include "fcs/fdir.hpp"
#include "fcs/model.hpp"
#include "fcs/trace.hpp"
#include "fcs/types.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace fcs {

struct RunMetrics {
  double rms_alpha_deg = 0.0, rms_beta_deg = 0.0, rms_p_deg_s = 0.0;
  double max_abs_alpha_deg = 0.0, max_abs_beta_deg = 0.0, max_abs_p_deg_s = 0.0;
  std::array<double, kSurfaces> total_variation_deg{};  // sum |u_{k+1} - u_k|
  std::array<double, kSurfaces> saturation_fraction{};  // fraction of steps with gamma on a position limit
  double allocation_error_rms = 0.0;                    // RMS of ||Z gamma - v|| (rad/s^2)
  std::int64_t steps = 0;
  std::int64_t deadline_misses = 0;  // filled by the distributed run
  bool bounded = true;               // every state finite over the run
  std::optional<FdirMetrics> fdir;   // runs with FDIR: its detections against the injected faults
};

class MetricsAccumulator {
 public:
  // Z maps gamma to achieved v; limits decide "on a position limit" (within limit_tolerance_rad).
  MetricsAccumulator(const EffectivenessMatrix& Z, const std::array<SurfaceLimits, kSurfaces>& limits,
                     double limit_tolerance_rad = 1e-9);
  void add(const TraceRow& row);
  RunMetrics result() const;

 private:
  EffectivenessMatrix Z_;
  std::array<SurfaceLimits, kSurfaces> limits_;
  double tol_;
  std::int64_t n_ = 0;
  double sum_sq_alpha_ = 0, sum_sq_beta_ = 0, sum_sq_p_ = 0;
  double max_alpha_ = 0, max_beta_ = 0, max_p_ = 0;
  std::array<double, kSurfaces> tv_{};
  std::array<std::int64_t, kSurfaces> on_limit_{};
  double sum_sq_alloc_ = 0;
  SurfaceVector u_last_ = SurfaceVector::Zero();
  bool bounded_ = true;
};

// The nearest-rank p-th percentile (0 < p <= 100) of values sorted ascending: the smallest value
// with at least p % of the values at or below it. NaN for no values. The plant's loop latency and
// the ping-pong floor both use it, so that fcs-bench-loop's ratios compare like with like.
double percentile_nearest_rank(const std::vector<double>& sorted, double p);

}  // namespace fcs
