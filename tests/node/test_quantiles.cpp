// StreamingQuantiles: every nearest-rank quantile within the stated relative error of the exact one
// (percentile_nearest_rank over every value sorted), on skewed, spread and signed samples; exact
// count, mean, minimum and maximum; memory fixed whatever the number of values.
#include "fcs/metrics.hpp"
#include "fcs/node/quantiles.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace fcs::test {
namespace {

constexpr double kError = 0.005;
constexpr double kSmallest = 1e-3, kLargest = 1e12;

void expect_within_bound(std::vector<double> values, const char* what) {
  node::StreamingQuantiles q(kError, kSmallest, kLargest);
  for (double v : values) q.add(v);
  std::sort(values.begin(), values.end());
  for (double p : {0.1, 1.0, 10.0, 25.0, 50.0, 75.0, 90.0, 99.0, 99.9, 99.99, 100.0}) {
    const double exact = percentile_nearest_rank(values, p);
    const double bound = std::abs(exact) < kSmallest ? kSmallest : kError * std::abs(exact) * (1.0 + 1e-9);
    EXPECT_LE(std::abs(q.quantile(p) - exact), bound) << what << ": p" << p << " exact " << exact;
  }
  EXPECT_EQ(q.count(), values.size());
  EXPECT_EQ(q.min(), values.front());
  EXPECT_EQ(q.max(), values.back());
  EXPECT_EQ(q.quantile(100.0), values.back()) << "the maximum is exact";
  EXPECT_EQ(q.out_of_range(), 0u);
}

TEST(StreamingQuantiles, EveryQuantileIsWithinTheStatedRelativeError) {
  std::mt19937_64 rng(7);
  std::vector<double> latency, uniform, lateness;
  // Loop latencies: lognormal around 400 us with a long tail; tick lateness: mostly tens of us, a
  // few ms; a uniform spread over five decades.
  std::lognormal_distribution<double> lat(std::log(400.0), 0.6);
  std::exponential_distribution<double> late(1.0 / 50.0);
  std::uniform_real_distribution<double> decades(-1.0, 4.0);
  for (int i = 0; i < 200000; ++i) {
    latency.push_back(lat(rng));
    lateness.push_back(i % 1000 == 0 ? 3000.0 + late(rng) : late(rng));
    uniform.push_back(std::pow(10.0, decades(rng)));
  }
  expect_within_bound(latency, "lognormal latency");
  expect_within_bound(lateness, "tick lateness");
  expect_within_bound(uniform, "five decades");
}

TEST(StreamingQuantiles, SignedValuesAndZeroKeepTheBound) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> jitter(0.0, 80.0);
  std::vector<double> v;
  for (int i = 0; i < 50000; ++i) v.push_back(i % 97 == 0 ? 0.0 : jitter(rng));
  expect_within_bound(v, "signed jitter");
}

TEST(StreamingQuantiles, MemoryIsFixedAndTheExactFiguresStayExact) {
  node::StreamingQuantiles q(kError, kSmallest, kLargest);
  const std::size_t buckets = q.buckets();
  double sum = 0.0;
  for (int i = 1; i <= 1000000; ++i) {
    q.add(static_cast<double>(i % 5000));
    sum += static_cast<double>(i % 5000);
  }
  EXPECT_EQ(q.buckets(), buckets) << "no growth with the number of values";
  EXPECT_LT(buckets * sizeof(std::uint64_t), 64u * 1024u) << "about 55 KB at 0.5 % over 1 ns .. 11.6 days in us";
  EXPECT_DOUBLE_EQ(q.mean(), sum / 1e6);
  EXPECT_EQ(q.min(), 0.0);
  EXPECT_EQ(q.max(), 4999.0);
}

TEST(StreamingQuantiles, OutOfRangeValuesAreCountedAndTheirQuantileIsTheExactExtreme) {
  node::StreamingQuantiles q(0.01, 1.0, 100.0);
  for (int i = 0; i < 10; ++i) q.add(50.0);
  q.add(1e6);
  EXPECT_EQ(q.out_of_range(), 1u);
  EXPECT_EQ(q.quantile(100.0), 1e6);
  EXPECT_NEAR(q.quantile(50.0), 50.0, 0.5);
  EXPECT_TRUE(std::isnan(node::StreamingQuantiles(0.01, 1.0, 100.0).quantile(50.0))) << "no values yet";
}

TEST(StreamingQuantiles, BadParametersAndNanAreRefusedByName) {
  EXPECT_THROW(node::StreamingQuantiles(0.0, 1.0, 2.0), std::invalid_argument);
  EXPECT_THROW(node::StreamingQuantiles(1.0, 1.0, 2.0), std::invalid_argument);
  EXPECT_THROW(node::StreamingQuantiles(0.01, 2.0, 1.0), std::invalid_argument);
  node::StreamingQuantiles q(0.01, 1.0, 2.0);
  try {
    q.add(std::nan(""));
    FAIL() << "NaN accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("NaN"), std::string::npos);
  }
  EXPECT_EQ(q.count(), 0u);
}

}  // namespace
}  // namespace fcs::test
