#include "fcs/node/quantiles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fcs::node {

// Bucket i >= 1 holds magnitudes in (smallest gamma^(i-1), smallest gamma^i], bucket 0 exactly
// `smallest`; gamma = (1 + e) / (1 - e), so the representative 2 smallest gamma^i / (gamma + 1) is
// within e of every magnitude of its bucket.
StreamingQuantiles::StreamingQuantiles(double relative_error, double smallest, double largest)
    : relative_error_(relative_error), smallest_(smallest), largest_(largest) {
  if (!(relative_error > 0.0 && relative_error < 1.0))
    throw std::invalid_argument(fmt::format("StreamingQuantiles: relative error {} is not in (0, 1)", relative_error));
  if (!(smallest > 0.0 && largest > smallest && std::isfinite(largest)))
    throw std::invalid_argument(
        fmt::format("StreamingQuantiles: range [{}, {}] is not 0 < smallest < largest", smallest, largest));
  log_gamma_ = std::log((1.0 + relative_error) / (1.0 - relative_error));
  const auto n = static_cast<std::size_t>(std::ceil(std::log(largest / smallest) / log_gamma_)) + 1;
  negative_.assign(n, 0);
  positive_.assign(n, 0);
}

std::size_t StreamingQuantiles::bucket_of(double magnitude) const {
  const double i = std::ceil(std::log(magnitude / smallest_) / log_gamma_);
  return std::min(positive_.size() - 1, static_cast<std::size_t>(std::max(0.0, i)));
}

double StreamingQuantiles::value_of(std::size_t bucket) const {
  const double gamma = std::exp(log_gamma_);
  return 2.0 * smallest_ * std::exp(static_cast<double>(bucket) * log_gamma_) / (gamma + 1.0);
}

void StreamingQuantiles::add(double v) {
  if (std::isnan(v)) throw std::invalid_argument("StreamingQuantiles: NaN value");
  min_ = count_ == 0 ? v : std::min(min_, v);
  max_ = count_ == 0 ? v : std::max(max_, v);
  ++count_;
  sum_ += v;
  const double m = std::abs(v);
  if (m < smallest_) {
    ++zero_;
  } else if (m > largest_) {
    ++(v < 0 ? overflow_negative_ : overflow_positive_);
  } else {
    ++(v < 0 ? negative_ : positive_)[bucket_of(m)];
  }
}

double StreamingQuantiles::mean() const { return count_ == 0 ? std::nan("") : sum_ / static_cast<double>(count_); }

double StreamingQuantiles::quantile(double p) const {
  if (count_ == 0) return std::nan("");
  const auto wanted = static_cast<std::uint64_t>(std::ceil(p / 100.0 * static_cast<double>(count_)));
  const std::uint64_t rank = std::min(count_, std::max<std::uint64_t>(wanted, 1));
  // The extremes are known exactly.
  if (rank == count_) return max_;
  if (rank == 1) return min_;
  const auto clip = [&](double v) { return std::clamp(v, min_, max_); };
  // Ascending: the negative overflow, negative magnitudes from the largest, zero, positive ones.
  std::uint64_t seen = overflow_negative_;
  if (seen >= rank) return min_;
  for (std::size_t i = negative_.size(); i-- > 0;) {
    seen += negative_[i];
    if (seen >= rank) return clip(-value_of(i));
  }
  seen += zero_;
  if (seen >= rank) return clip(0.0);
  for (std::size_t i = 0; i < positive_.size(); ++i) {
    seen += positive_[i];
    if (seen >= rank) return clip(value_of(i));
  }
  return max_;
}

}  // namespace fcs::node
