// Run-long statistics in fixed memory: a logarithmic histogram of values (latencies, tick lateness)
// whose nearest-rank quantiles are within a stated relative error of the exact ones, with the count,
// sum, minimum and maximum kept exactly. Memory is fixed at construction, whatever the run's length.
#pragma once

#include <cstdint>
#include <vector>

namespace fcs::node {

class StreamingQuantiles {
 public:
  // relative_error: 0 < e < 1; magnitudes in [smallest, largest] land in buckets of relative width
  // 2e, so a quantile of them is off by at most e of its value. Magnitudes below `smallest` count as
  // 0 (absolute error < smallest); above `largest` in an overflow bucket whose quantile is the exact
  // maximum (or minimum, for negatives) and counted in out_of_range(). Throws std::invalid_argument.
  StreamingQuantiles(double relative_error, double smallest, double largest);

  void add(double v);
  // The nearest-rank p-th percentile (0 < p <= 100), as percentile_nearest_rank on every value
  // sorted, within the stated error; clipped to [min, max], the extremes exact. NaN before the first value.
  double quantile(double p) const;

  std::uint64_t count() const { return count_; }
  double min() const { return min_; }
  double max() const { return max_; }
  double mean() const;
  double relative_error() const { return relative_error_; }
  std::uint64_t out_of_range() const { return overflow_negative_ + overflow_positive_; }
  std::size_t buckets() const { return positive_.size() + negative_.size() + 1; }

 private:
  std::size_t bucket_of(double magnitude) const;
  double value_of(std::size_t bucket) const;  // the bucket's representative magnitude

  double relative_error_, smallest_, largest_;
  double log_gamma_;
  std::vector<std::uint64_t> negative_, positive_;  // by magnitude bucket
  std::uint64_t zero_ = 0, overflow_negative_ = 0, overflow_positive_ = 0;
  std::uint64_t count_ = 0;
  double sum_ = 0.0, min_ = 0.0, max_ = 0.0;
};

}  // namespace fcs::node
