// The uncertainty summary.json states: Clopper-Pearson bounds against their closed form (0 of N),
// published values and scipy's beta quantiles over a grid; the bootstrap's reproducibility and
// coverage; Spearman's rho against scipy's.
#include "fcs/campaign/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace fcs::campaign {
namespace {

// One-sided at 95 %: 0 departures in N runs bound P(departed) by 1 - 0.05^(1/N), the tail 0.05 on
// the upper side alone (a two-sided 95 % interval's upper end, 1 - 0.025^(1/N), is the bound at 97.5 %).
TEST(CampaignStatistics, ZeroOfNHasTheUpperBoundOneMinusAlphaToTheOneOverN) {
  for (const std::int64_t n : {1LL, 2LL, 10LL, 59LL, 100LL, 1000LL, 4321LL, 1000000LL}) {
    const BinomialBounds b = clopper_pearson(0, n, 0.95);
    // In long double, so that the closed form itself keeps its digits for large N.
    const auto nl = static_cast<long double>(n);
    const auto expected = static_cast<double>(1.0L - std::pow(0.05L, 1.0L / nl));
    EXPECT_NEAR(b.upper_bound, expected, 1e-14 * expected) << n;
    const auto two_sided = static_cast<double>(1.0L - std::pow(0.025L, 1.0L / nl));
    EXPECT_NEAR(b.interval.upper, two_sided, 1e-14 * two_sided) << n;
    EXPECT_EQ(b.interval.lower, 0.0);
    EXPECT_EQ(b.lower_bound, 0.0);
    EXPECT_EQ(b.estimate, 0.0);
  }
  // The rule of three: about 3 / N for large N.
  EXPECT_NEAR(clopper_pearson(0, 1000, 0.95).upper_bound, 0.002991249545, 1e-12);
  EXPECT_NEAR(clopper_pearson(0, 1000, 0.99).upper_bound, 1.0 - std::pow(0.01, 1e-3), 1e-15);
  // N of N mirrors it.
  EXPECT_NEAR(clopper_pearson(1000, 1000, 0.95).lower_bound, std::pow(0.05, 1e-3), 1e-15);
}

// Two-sided 95 % Clopper-Pearson intervals as tables print them (4 decimals).
TEST(CampaignStatistics, KOfNMatchesPublishedClopperPearsonIntervals) {
  struct Row {
    std::int64_t k, n;
    double lower, upper;
  };
  for (const Row& r : {Row{0, 10, 0.0, 0.3085}, Row{1, 10, 0.0025, 0.4450}, Row{3, 10, 0.0667, 0.6525},
                       Row{5, 10, 0.1871, 0.8129}, Row{10, 10, 0.6915, 1.0}, Row{7, 20, 0.1539, 0.5922}}) {
    const BinomialBounds b = clopper_pearson(r.k, r.n, 0.95);
    EXPECT_NEAR(b.interval.lower, r.lower, 5e-5) << r.k << " of " << r.n;
    EXPECT_NEAR(b.interval.upper, r.upper, 5e-5) << r.k << " of " << r.n;
    EXPECT_EQ(b.estimate, static_cast<double>(r.k) / static_cast<double>(r.n));
  }
}

// Runs /usr/bin/python3 with a script, returns what it prints; the test fails when it cannot.
std::string python(const std::string& script) {
  const std::string cmd = "/usr/bin/python3 -c '" + script + "' 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
  std::string out;
  if (!p) return out;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p.get()) != nullptr) out += buf;
  return out;
}

// Every bound over a grid of k, n and confidence, against scipy.stats.beta's quantiles (the exact
// binomial interval's definition), to 1e-9 relative.
TEST(CampaignStatistics, ClopperPearsonMatchesScipyOverAGrid) {
  const std::string out = python(
      "from scipy.stats import beta\n"
      "for n in (1, 7, 30, 100, 1000, 20000):\n"
      "  for k in sorted(set(k for k in (0, 1, 2, n // 10, n // 2, n - 1, n) if k <= n)):\n"
      "    for c in (0.9, 0.95, 0.99):\n"
      "      a = 1 - c\n"
      "      lo = 0.0 if k == 0 else beta.ppf(a / 2, k, n - k + 1)\n"
      "      hi = 1.0 if k == n else beta.ppf(1 - a / 2, k + 1, n - k)\n"
      "      ub = 1.0 if k == n else beta.ppf(1 - a, k + 1, n - k)\n"
      "      lb = 0.0 if k == 0 else beta.ppf(a, k, n - k + 1)\n"
      "      print(k, n, c, repr(lo), repr(hi), repr(ub), repr(lb))\n");
  std::istringstream in(out);
  int rows = 0;
  std::int64_t k = 0, n = 0;
  double c = 0, lo = 0, hi = 0, ub = 0, lb = 0;
  while (in >> k >> n >> c >> lo >> hi >> ub >> lb) {
    const BinomialBounds b = clopper_pearson(k, n, c);
    const std::string what = std::to_string(k) + " of " + std::to_string(n) + " at " + std::to_string(c);
    EXPECT_NEAR(b.interval.lower, lo, 1e-9 * lo + 1e-300) << what;
    EXPECT_NEAR(b.interval.upper, hi, 1e-9 * hi) << what;
    EXPECT_NEAR(b.upper_bound, ub, 1e-9 * ub) << what;
    EXPECT_NEAR(b.lower_bound, lb, 1e-9 * lb + 1e-300) << what;
    ++rows;
  }
  EXPECT_EQ(rows, 108) << "scipy's output:\n" << out;  // the grid: 6 sizes, their distinct k, 3 confidences
}

TEST(CampaignStatistics, IncompleteBetaHasItsClosedForms) {
  for (const double x : {0.0, 1e-9, 0.1, 0.5, 0.9, 1.0}) {
    EXPECT_NEAR(incomplete_beta(1.0, 1.0, x), x, 1e-15);
    EXPECT_NEAR(incomplete_beta(3.0, 1.0, x), x * x * x, 1e-15);
    EXPECT_NEAR(incomplete_beta(1.0, 4.0, x), 1.0 - std::pow(1.0 - x, 4.0), 1e-14);
  }
  EXPECT_NEAR(incomplete_beta(250.0, 250.0, 0.5), 0.5, 1e-13);
  EXPECT_NEAR(incomplete_beta_inverse(2.0, 3.0, incomplete_beta(2.0, 3.0, 0.3)), 0.3, 1e-14);
  EXPECT_THROW(incomplete_beta(0.0, 1.0, 0.5), std::domain_error);
  EXPECT_THROW(clopper_pearson(3, 2, 0.95), std::domain_error);
  EXPECT_TRUE(std::isnan(clopper_pearson(0, 0, 0.95).upper_bound));
}

std::vector<double> one_to(int n) {
  std::vector<double> v;
  for (int i = 1; i <= n; ++i) v.push_back(i);
  return v;
}

// The same stream gives the same intervals; another stream other ones.
TEST(CampaignStatistics, TheBootstrapIsAFunctionOfItsStream) {
  const std::vector<double> v = one_to(200);
  const auto a = bootstrap_intervals(v, 500, 0.95, bootstrap_stream(1, "x:rms.alpha_deg"));
  const auto b = bootstrap_intervals(v, 500, 0.95, bootstrap_stream(1, "x:rms.alpha_deg"));
  const auto c = bootstrap_intervals(v, 500, 0.95, bootstrap_stream(2, "x:rms.alpha_deg"));
  EXPECT_EQ(a.mean.lower, b.mean.lower);
  EXPECT_EQ(a.p95.upper, b.p95.upper);
  EXPECT_NE(a.mean.lower, c.mean.lower);
  const auto one = bootstrap_intervals({4.5}, 100, 0.95, bootstrap_stream(1, "y"));
  EXPECT_EQ(one.mean.lower, 4.5);
  EXPECT_EQ(one.p99.upper, 4.5);
  EXPECT_TRUE(std::isnan(bootstrap_intervals({}, 100, 0.95, bootstrap_stream(1, "y")).mean.lower));
}

// Over many samples of a normal, the 95 % interval of the mean holds the true mean in about 95 % of
// them, and its width is about the normal theory's 2 x 1.96 sigma / sqrt(n).
TEST(CampaignStatistics, TheBootstrapIntervalOfTheMeanCoversIt) {
  int covered = 0;
  double width = 0.0;
  const int samples = 200, n = 100;
  for (int s = 0; s < samples; ++s) {
    RandomStream r(99, s, "sample");
    std::vector<double> v;
    for (int i = 0; i < n; ++i) {
      const double u1 = 1.0 - r.uniform01(), u2 = r.uniform01();
      v.push_back(10.0 + 2.0 * std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2));
    }
    const auto b = bootstrap_intervals(v, 1000, 0.95, bootstrap_stream(7, "coverage:" + std::to_string(s)));
    covered += b.mean.lower <= 10.0 && 10.0 <= b.mean.upper ? 1 : 0;
    width += b.mean.upper - b.mean.lower;
  }
  EXPECT_GE(covered, 180);  // 95 % of 200 is 190; the percentile bootstrap undercovers a little at n = 100
  EXPECT_LE(covered, 199);
  EXPECT_NEAR(width / samples, 2.0 * 1.96 * 2.0 / std::sqrt(n), 0.1 * 2.0 * 1.96 * 2.0 / std::sqrt(n));
}

TEST(CampaignStatistics, SpearmanMatchesScipy) {
  EXPECT_NEAR(spearman({1, 2, 3, 4, 5}, {5, 6, 7, 8, 7}), 0.8207826816681233, 1e-15);
  EXPECT_NEAR(spearman({1, 1, 2, 2, 3, 0}, {0, 1, 0, 1, 1, 0}), 0.5025189076296059, 1e-15);
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3, 4}, {10, 20, 30, 1000}), 1.0);
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0);
  EXPECT_TRUE(std::isnan(spearman({1, 2, 3}, {5, 5, 5})));
  EXPECT_TRUE(std::isnan(spearman({1, 2}, {1, 2})));
  EXPECT_EQ(average_ranks({3, 1, 3, 2}), (std::vector<double>{3.5, 1, 3.5, 2}));
}

}  // namespace
}  // namespace fcs::campaign
