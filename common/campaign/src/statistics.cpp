#include "fcs/campaign/statistics.hpp"

#include "fcs/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace fcs::campaign {

namespace {

// log Gamma(x) for x > 0 (lgamma_r: std::lgamma writes the global signgam, a race between threads).
double log_gamma(double x) {
  int sign = 0;
  return ::lgamma_r(x, &sign);
}

// The continued fraction of I_x(a, b) (modified Lentz; Numerical Recipes' betacf), converging for
// x < (a + 1) / (a + b + 2) in about sqrt(max(a, b)) terms.
double beta_fraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300, kEpsilon = 1e-16;
  constexpr int kMaxTerms = 100000000;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0, d = 1.0 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= kMaxTerms; ++m) {
    const double md = m, m2 = 2.0 * md;
    double aa = md * (b - md) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + md) * (qab + md) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < kEpsilon) return h;
  }
  throw std::runtime_error("incomplete beta: the continued fraction did not converge");
}

// The tail `tail` of a one-sided Clopper-Pearson bound: the upper bound of k of n.
double upper_bound_of(std::int64_t k, std::int64_t n, double tail) {
  if (k >= n) return 1.0;
  const double nd = static_cast<double>(n);
  if (k == 0) return -std::expm1(std::log(tail) / nd);  // 1 - tail^(1/n), exactly
  return incomplete_beta_inverse(static_cast<double>(k) + 1.0, nd - static_cast<double>(k), 1.0 - tail);
}

double lower_bound_of(std::int64_t k, std::int64_t n, double tail) {
  if (k <= 0) return 0.0;
  const double nd = static_cast<double>(n);
  if (k == n) return std::exp(std::log(tail) / nd);  // tail^(1/n)
  return incomplete_beta_inverse(static_cast<double>(k), nd - static_cast<double>(k) + 1.0, tail);
}

// The nearest-rank percentile p of sorted values with per-position counts summing to n: the
// value at which the running count first reaches ceil(p n / 100).
double counted_percentile(const std::vector<double>& sorted, const std::vector<std::uint32_t>& counts, double p) {
  const auto n = static_cast<double>(sorted.size());
  const auto rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(p / 100.0 * n)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    seen += counts[i];
    if (seen >= rank) return sorted[i];
  }
  return sorted.back();
}

}  // namespace

double incomplete_beta(double a, double b, double x) {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0 && x <= 1.0) || !std::isfinite(a) || !std::isfinite(b)) {
    throw std::domain_error("incomplete beta: needs a, b > 0 and 0 <= x <= 1");
  }
  if (x == 0.0 || x == 1.0) return x;
  const double front = std::exp(log_gamma(a + b) - log_gamma(a) - log_gamma(b) + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_fraction(a, b, x) / a;
  return 1.0 - front * beta_fraction(b, a, 1.0 - x) / b;
}

double incomplete_beta_inverse(double a, double b, double q) {
  if (!(q >= 0.0 && q <= 1.0)) throw std::domain_error("incomplete beta inverse: needs 0 <= q <= 1");
  if (q == 0.0) return 0.0;
  if (q == 1.0) return 1.0;
  double lo = 0.0, hi = 1.0;
  // I_x is increasing in x: halve [lo, hi] until it is a relative 1e-15 wide or has no midpoint.
  for (int i = 0; i < 2000; ++i) {
    const double mid = lo + 0.5 * (hi - lo);
    if (mid <= lo || mid >= hi || hi - lo <= 1e-15 * hi) break;
    (incomplete_beta(a, b, mid) < q ? lo : hi) = mid;
  }
  return lo + 0.5 * (hi - lo);
}

BinomialBounds clopper_pearson(std::int64_t k, std::int64_t n, double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0)) throw std::domain_error("clopper_pearson: confidence in (0, 1)");
  if (k < 0 || k > n) throw std::domain_error("clopper_pearson: needs 0 <= k <= n");
  BinomialBounds b;
  b.k = k;
  b.n = n;
  if (n == 0) {
    b.estimate = b.interval.lower = b.interval.upper = b.upper_bound = b.lower_bound = kNaN;
    return b;
  }
  const double alpha = 1.0 - confidence;
  b.estimate = static_cast<double>(k) / static_cast<double>(n);
  b.interval = {lower_bound_of(k, n, alpha / 2.0), upper_bound_of(k, n, alpha / 2.0)};
  b.upper_bound = upper_bound_of(k, n, alpha);
  b.lower_bound = lower_bound_of(k, n, alpha);
  return b;
}

RandomStream bootstrap_stream(std::uint64_t seed, const std::string& what) {
  // Run -1 is no run's: the bootstrap's streams never coincide with a parameter's.
  return RandomStream(seed, -1, "bootstrap:" + what);
}

BootstrapIntervals bootstrap_intervals(const std::vector<double>& values, int resamples, double confidence,
                                       RandomStream stream) {
  BootstrapIntervals out{{kNaN, kNaN}, {kNaN, kNaN}, {kNaN, kNaN}, {kNaN, kNaN}};
  if (values.empty() || resamples < 1) return out;
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  const auto resamples_n = static_cast<std::size_t>(resamples);
  std::vector<double> means(resamples_n), p50(resamples_n), p95(resamples_n), p99(resamples_n);
  std::vector<std::uint32_t> counts(n);
  for (std::size_t b = 0; b < resamples_n; ++b) {
    std::fill(counts.begin(), counts.end(), 0u);
    // A resample is n draws of a position; its statistics depend only on how often each was drawn.
    for (std::size_t i = 0; i < n; ++i) {
      const auto at = std::min(n - 1, static_cast<std::size_t>(stream.uniform01() * static_cast<double>(n)));
      ++counts[at];
    }
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) sum += static_cast<double>(counts[i]) * sorted[i];
    means[b] = sum / static_cast<double>(n);
    p50[b] = counted_percentile(sorted, counts, 50.0);
    p95[b] = counted_percentile(sorted, counts, 95.0);
    p99[b] = counted_percentile(sorted, counts, 99.0);
  }
  const double tail = 100.0 * (1.0 - confidence) / 2.0;
  auto interval = [tail](std::vector<double>& stats) {
    std::sort(stats.begin(), stats.end());
    return Interval{percentile_nearest_rank(stats, std::max(tail, 1e-9)), percentile_nearest_rank(stats, 100.0 - tail)};
  };
  out.mean = interval(means);
  out.p50 = interval(p50);
  out.p95 = interval(p95);
  out.p99 = interval(p99);
  return out;
}

std::vector<double> average_ranks(const std::vector<double>& values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> ranks(values.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && values[order[j + 1]] == values[order[i]]) ++j;
    const double rank = 0.5 * static_cast<double>(i + j) + 1.0;  // the average of ranks i+1 .. j+1
    for (std::size_t t = i; t <= j; ++t) ranks[order[t]] = rank;
    i = j + 1;
  }
  return ranks;
}

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) throw std::invalid_argument("spearman: x and y differ in length");
  const std::size_t n = x.size();
  if (n < 3) return kNaN;
  const std::vector<double> rx = average_ranks(x), ry = average_ranks(y);
  const double mean = 0.5 * (static_cast<double>(n) + 1.0);  // of ranks 1..n, ties included
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = rx[i] - mean, dy = ry[i] - mean;
    sxy += dx * dy;
    sxx += dx * dx;
    syy += dy * dy;
  }
  if (sxx == 0.0 || syy == 0.0) return kNaN;
  return sxy / std::sqrt(sxx * syy);
}

}  // namespace fcs::campaign
