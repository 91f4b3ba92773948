#include "fcs/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace fcs {

MetricsAccumulator::MetricsAccumulator(const EffectivenessMatrix& Z, const std::array<SurfaceLimits, kSurfaces>& limits,
                                       double limit_tolerance_rad)
    : Z_(Z), limits_(limits), tol_(limit_tolerance_rad) {}

void MetricsAccumulator::add(const TraceRow& row) {
  // Tracking errors against r = [alpha_ref, beta_ref, p_ref], in deg and deg/s.
  const double ea = (row.x[0] - row.r[0]) * kDegPerRad;
  const double eb = (row.x[1] - row.r[1]) * kDegPerRad;
  const double ep = (row.x[2] - row.r[2]) * kDegPerRad;
  sum_sq_alpha_ += ea * ea;
  sum_sq_beta_ += eb * eb;
  sum_sq_p_ += ep * ep;
  max_alpha_ = std::max(max_alpha_, std::abs(ea));
  max_beta_ = std::max(max_beta_, std::abs(eb));
  max_p_ = std::max(max_p_, std::abs(ep));
  for (int i = 0; i < kSurfaces; ++i) {
    const auto si = static_cast<std::size_t>(i);
    if (n_ > 0) tv_[si] += std::abs(row.u[i] - u_last_[i]) * kDegPerRad;
    const SurfaceLimits& l = limits_[si];
    if (row.gamma[i] <= l.position_min_rad + tol_ || row.gamma[i] >= l.position_max_rad - tol_) ++on_limit_[si];
  }
  u_last_ = row.u;
  const double alloc = (Z_ * row.gamma - row.v).norm();
  sum_sq_alloc_ += alloc * alloc;
  if (!row.x.allFinite()) bounded_ = false;
  ++n_;
}

RunMetrics MetricsAccumulator::result() const {
  RunMetrics m;
  m.steps = n_;
  m.bounded = bounded_;
  if (n_ == 0) return m;
  const double n = static_cast<double>(n_);
  m.rms_alpha_deg = std::sqrt(sum_sq_alpha_ / n);
  m.rms_beta_deg = std::sqrt(sum_sq_beta_ / n);
  m.rms_p_deg_s = std::sqrt(sum_sq_p_ / n);
  m.max_abs_alpha_deg = max_alpha_;
  m.max_abs_beta_deg = max_beta_;
  m.max_abs_p_deg_s = max_p_;
  m.total_variation_deg = tv_;
  for (int i = 0; i < kSurfaces; ++i) {
    const auto si = static_cast<std::size_t>(i);
    m.saturation_fraction[si] = static_cast<double>(on_limit_[si]) / n;
  }
  m.allocation_error_rms = std::sqrt(sum_sq_alloc_ / n);
  return m;
}

double percentile_nearest_rank(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::nan("");
  const auto r = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(sorted.size())));
  return sorted[std::min(sorted.size(), std::max<std::size_t>(r, 1)) - 1];
}

}  // namespace fcs
