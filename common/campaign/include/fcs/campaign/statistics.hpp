// The uncertainty of a campaign's figures (summary.json, --until): exact binomial (Clopper-Pearson)
// intervals for proportions, seeded percentile-bootstrap intervals for means and percentiles, and
// Spearman rank correlations for the sensitivity of the outcomes to the dispersed parameters.
// Everything is a function of its inputs alone: the bootstrap draws from a RandomStream its caller
// keys, so a summary is the same for any thread count and any sharding of the runs.
#pragma once

#include "fcs/campaign/random.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace fcs::campaign {

// What a statistic of no data is.
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The regularized incomplete beta function I_x(a, b) (a, b > 0, 0 <= x <= 1), by its continued
// fraction. Throws std::domain_error for arguments outside that range.
double incomplete_beta(double a, double b, double x);

// The x in [0, 1] with I_x(a, b) = q (0 <= q <= 1), by bisection to a relative 1e-15.
double incomplete_beta_inverse(double a, double b, double q);

struct Interval {
  double lower, upper;
};

// k of n runs. `interval` is two-sided at `confidence` (each tail (1 - confidence) / 2); `upper_bound`
// and `lower_bound` are one-sided at `confidence` (the tail 1 - confidence on one side): with k = 0
// the upper bound is 1 - (1 - confidence)^(1/n). n = 0: every number NaN.
struct BinomialBounds {
  std::int64_t k = 0, n = 0;
  double estimate = 0.0;  // k / n
  Interval interval{0.0, 1.0};
  double upper_bound = 1.0, lower_bound = 0.0;
};
BinomialBounds clopper_pearson(std::int64_t k, std::int64_t n, double confidence);

// Percentile-bootstrap intervals (two-sided at `confidence`) of the mean and the nearest-rank
// percentiles of `values` (finite), from `resamples` resamples with replacement drawn from `stream`.
// No values: NaN; one value: that value.
struct BootstrapIntervals {
  Interval mean, p50, p95, p99;
};
BootstrapIntervals bootstrap_intervals(const std::vector<double>& values, int resamples, double confidence,
                                       RandomStream stream);

// The stream a bootstrap of `what` draws from: keyed by the campaign's seed and the name alone.
RandomStream bootstrap_stream(std::uint64_t seed, const std::string& what);

// Ranks 1..n of values, ties given their average rank.
std::vector<double> average_ranks(const std::vector<double>& values);
// Spearman's rank correlation of x and y (same length): the Pearson correlation of their average
// ranks; NaN with fewer than 3 pairs or when either is constant.
double spearman(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace fcs::campaign
