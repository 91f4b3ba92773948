// Run metrics (SPEC §10) on a hand-made trace, and the reference profile (A10).
#include "fcs/metrics.hpp"
#include "fcs/reference.hpp"
#include "fcs/trace.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace fcs {
namespace {

EffectivenessMatrix paper_Z() { return test::paper_Z_gamma().bottomRows<3>(); }

// Four steps; every number chosen so the expected metrics can be worked out by hand.
std::vector<TraceRow> known_trace() {
  const auto lim = test::paper_limits();
  std::vector<TraceRow> rows(4);
  const double alpha_err[4] = {0.01, -0.02, 0.03, 0.0};  // rad
  const double beta_err[4] = {0.0, 0.004, 0.0, -0.002};  // rad
  const double p_err[4] = {0.1, 0.1, -0.1, -0.3};        // rad/s
  const double r_alpha[4] = {0.0, 0.0, 0.0873, 0.0873};
  const double r_p[4] = {0.0, 0.1745, 0.1745, 0.0};
  // u per surface (rad); u_0 = 0 so the first increment is the same whichever way it is counted.
  const double u0[4] = {0.0, 0.1, -0.1, -0.1};
  const double u3[4] = {0.0, 0.5, 0.5, 0.2};
  for (int k = 0; k < 4; ++k) {
    TraceRow& row = rows[static_cast<std::size_t>(k)];
    row.step = k;
    row.t_s = k * 0.001;
    row.r << r_alpha[k], 0.0, r_p[k];
    row.x << r_alpha[k] + alpha_err[k], beta_err[k], r_p[k] + p_err[k], 0.01 * k, -0.01 * k;
    row.u << u0[k], 0.0, 0.0, u3[k], 0.0;
    // gamma: left elevon on +30 deg at step 1 only; left AMT on 0 (its lower limit) at steps 0 and 3;
    // right AMT on 60 deg at step 2; the others strictly inside.
    row.gamma << 0.1, 0.05, -0.05, 0.2, 0.3;
    if (k == 1) row.gamma[0] = lim[0].position_max_rad;
    if (k == 0 || k == 3) row.gamma[3] = 0.0;
    if (k == 2) row.gamma[4] = lim[4].position_max_rad;
    row.v << 0.5 * k, -0.2, 0.1;
  }
  return rows;
}

TEST(Metrics, RmsAndMaxOfAKnownTrace) {
  MetricsAccumulator acc(paper_Z(), test::paper_limits());
  for (const auto& r : known_trace()) acc.add(r);
  const RunMetrics m = acc.result();
  const double d = kDegPerRad;
  // RMS = sqrt(mean(e^2)) in degrees.
  EXPECT_NEAR(m.rms_alpha_deg, std::sqrt((1e-4 + 4e-4 + 9e-4 + 0.0) / 4) * d, 1e-12);
  EXPECT_NEAR(m.rms_beta_deg, std::sqrt((0.0 + 16e-6 + 0.0 + 4e-6) / 4) * d, 1e-12);
  EXPECT_NEAR(m.rms_p_deg_s, std::sqrt((0.01 + 0.01 + 0.01 + 0.09) / 4) * d, 1e-12);
  EXPECT_NEAR(m.max_abs_alpha_deg, 0.03 * d, 1e-12);
  EXPECT_NEAR(m.max_abs_beta_deg, 0.004 * d, 1e-12);
  EXPECT_NEAR(m.max_abs_p_deg_s, 0.3 * d, 1e-12);
  EXPECT_EQ(m.steps, 4);
  EXPECT_TRUE(m.bounded);
}

TEST(Metrics, TotalVariationOfTheCommand) {
  MetricsAccumulator acc(paper_Z(), test::paper_limits());
  for (const auto& r : known_trace()) acc.add(r);
  const RunMetrics m = acc.result();
  // Left elevon: 0 -> 0.1 -> -0.1 -> -0.1: 0.1 + 0.2 + 0 = 0.3 rad. Left AMT: 0.5 + 0 + 0.3 = 0.8 rad.
  EXPECT_NEAR(m.total_variation_deg[0], 0.3 * kDegPerRad, 1e-12);
  EXPECT_NEAR(m.total_variation_deg[1], 0.0, 1e-15);
  EXPECT_NEAR(m.total_variation_deg[2], 0.0, 1e-15);
  EXPECT_NEAR(m.total_variation_deg[3], 0.8 * kDegPerRad, 1e-12);
  EXPECT_NEAR(m.total_variation_deg[4], 0.0, 1e-15);
}

TEST(Metrics, SaturationFraction) {
  MetricsAccumulator acc(paper_Z(), test::paper_limits());
  for (const auto& r : known_trace()) acc.add(r);
  const RunMetrics m = acc.result();
  EXPECT_DOUBLE_EQ(m.saturation_fraction[0], 0.25);  // 1 of 4 on +30 deg
  EXPECT_DOUBLE_EQ(m.saturation_fraction[1], 0.0);
  EXPECT_DOUBLE_EQ(m.saturation_fraction[2], 0.0);
  EXPECT_DOUBLE_EQ(m.saturation_fraction[3], 0.5);   // 2 of 4 on 0 (the AMT's lower limit)
  EXPECT_DOUBLE_EQ(m.saturation_fraction[4], 0.25);  // 1 of 4 on 60 deg
}

TEST(Metrics, SaturationToleranceDecidesOnTheLimit) {
  const auto lim = test::paper_limits();
  TraceRow row;
  row.gamma << lim[0].position_max_rad - 1e-6, lim[1].position_min_rad + 1e-12, 0.0, 0.0, 0.0;
  MetricsAccumulator tight(paper_Z(), lim, 1e-9);
  tight.add(row);
  const RunMetrics a = tight.result();
  EXPECT_EQ(a.saturation_fraction[0], 0.0);  // 1e-6 away: not on the limit
  EXPECT_EQ(a.saturation_fraction[1], 1.0);  // 1e-12 away: on it
  MetricsAccumulator loose(paper_Z(), lim, 1e-5);
  loose.add(row);
  EXPECT_EQ(loose.result().saturation_fraction[0], 1.0);
}

TEST(Metrics, AllocationErrorRms) {
  const EffectivenessMatrix Z = paper_Z();
  MetricsAccumulator acc(Z, test::paper_limits());
  double sum = 0.0;
  for (const auto& r : known_trace()) {
    acc.add(r);
    sum += (Z * r.gamma - r.v).squaredNorm();
  }
  EXPECT_NEAR(acc.result().allocation_error_rms, std::sqrt(sum / 4), 1e-12);
  // An exactly allocated trace has zero error.
  MetricsAccumulator exact(Z, test::paper_limits());
  TraceRow row;
  row.gamma << 0.01, -0.02, 0.03, 0.1, 0.05;
  row.v = Z * row.gamma;
  exact.add(row);
  EXPECT_NEAR(exact.result().allocation_error_rms, 0.0, 1e-15);
}

TEST(Metrics, NonFiniteStateMarksTheRunUnbounded) {
  MetricsAccumulator acc(paper_Z(), test::paper_limits());
  auto rows = known_trace();
  acc.add(rows[0]);
  EXPECT_TRUE(acc.result().bounded);
  rows[1].x[2] = std::numeric_limits<double>::quiet_NaN();
  acc.add(rows[1]);
  acc.add(rows[2]);
  EXPECT_FALSE(acc.result().bounded);
  MetricsAccumulator inf(paper_Z(), test::paper_limits());
  rows[0].x[4] = std::numeric_limits<double>::infinity();
  inf.add(rows[0]);
  EXPECT_FALSE(inf.result().bounded);
}

TEST(Metrics, EmptyRunHasZeroSteps) {
  MetricsAccumulator acc(paper_Z(), test::paper_limits());
  const RunMetrics m = acc.result();
  EXPECT_EQ(m.steps, 0);
  EXPECT_TRUE(std::isfinite(m.rms_alpha_deg));
}

// ---------------------------------------------------------------- reference profile, A10

ReferenceProfile a10() {
  return ReferenceProfile({ReferenceStep{0, 5 * kRadPerDeg, 7.0, 13.0}, ReferenceStep{2, 10 * kRadPerDeg, 6.0, 16.0}});
}

TEST(Reference, A10Steps) {
  const ReferenceProfile r = a10();
  struct Probe {
    double t, alpha_deg, p_deg_s;
  };
  for (const Probe& pr : {Probe{0.0, 0, 0}, Probe{5.999, 0, 0}, Probe{6.0, 0, 10}, Probe{6.5, 0, 10}, Probe{7.0, 5, 10},
                          Probe{10.0, 5, 10}, Probe{12.999, 5, 10}, Probe{13.0, 0, 10}, Probe{15.999, 0, 10},
                          Probe{16.0, 0, 0}, Probe{19.999, 0, 0}, Probe{20.0, 0, 0}}) {
    const AxisVector v = r.evaluate(pr.t);
    EXPECT_NEAR(v[0], pr.alpha_deg * kRadPerDeg, 1e-15) << "t = " << pr.t;
    EXPECT_EQ(v[1], 0.0) << "t = " << pr.t;  // beta_ref = 0 always
    EXPECT_NEAR(v[2], pr.p_deg_s * kRadPerDeg, 1e-15) << "t = " << pr.t;
  }
}

TEST(Reference, StartInclusiveEndExclusive) {
  const ReferenceProfile r = a10();
  EXPECT_EQ(r.evaluate(std::nextafter(7.0, 0.0))[0], 0.0);
  EXPECT_EQ(r.evaluate(7.0)[0], 5 * kRadPerDeg);
  EXPECT_EQ(r.evaluate(std::nextafter(13.0, 0.0))[0], 5 * kRadPerDeg);
  EXPECT_EQ(r.evaluate(13.0)[0], 0.0);
  EXPECT_EQ(r.evaluate(std::nextafter(6.0, 0.0))[2], 0.0);
  EXPECT_EQ(r.evaluate(6.0)[2], 10 * kRadPerDeg);
  EXPECT_EQ(r.evaluate(std::nextafter(16.0, 0.0))[2], 10 * kRadPerDeg);
  EXPECT_EQ(r.evaluate(16.0)[2], 0.0);
  EXPECT_EQ(r.steps().size(), 2u);
}

TEST(Reference, StepsAddUpAndEmptyIsZero) {
  EXPECT_EQ(ReferenceProfile().evaluate(3.0), AxisVector::Zero());
  const ReferenceProfile r({ReferenceStep{1, 0.1, 0.0, 2.0}, ReferenceStep{1, -0.03, 1.0, 3.0}});
  EXPECT_NEAR(r.evaluate(0.5)[1], 0.1, 1e-16);
  EXPECT_NEAR(r.evaluate(1.5)[1], 0.07, 1e-16);
  EXPECT_NEAR(r.evaluate(2.5)[1], -0.03, 1e-16);
  EXPECT_EQ(r.evaluate(3.0)[1], 0.0);
  EXPECT_EQ(r.evaluate(1.5)[0], 0.0);
  EXPECT_EQ(r.evaluate(1.5)[2], 0.0);
}

TEST(Reference, OnTheLoopTimeGrid) {
  // On t_k = step_time(k, 1 ms), the same inclusive / exclusive rule applies to the t the loop uses.
  const ReferenceProfile r = a10();
  int alpha_on = 0, p_on = 0;
  for (std::int64_t k = 0; k < 20000; ++k) {
    const double t = step_time(k, 0.001);
    const AxisVector v = r.evaluate(t);
    const bool a = t >= 7.0 && t < 13.0, p = t >= 6.0 && t < 16.0;
    ASSERT_EQ(v[0], a ? 5 * kRadPerDeg : 0.0) << "k = " << k;
    ASSERT_EQ(v[2], p ? 10 * kRadPerDeg : 0.0) << "k = " << k;
    alpha_on += a;
    p_on += p;
  }
  // About 6 s and 10 s worth of steps (+-1 step for the rounding of k * dt at the edges).
  EXPECT_NEAR(alpha_on, 6000, 1);
  EXPECT_NEAR(p_on, 10000, 1);
  EXPECT_EQ(step_time(7000, 0.001), 7000 * 0.001);
}

}  // namespace
}  // namespace fcs

TEST(Percentile, NearestRank) {
  const std::vector<double> v = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_EQ(fcs::percentile_nearest_rank(v, 50.0), 5.0);  // 5 of 10 at or below it
  EXPECT_EQ(fcs::percentile_nearest_rank(v, 99.0), 10.0);
  EXPECT_EQ(fcs::percentile_nearest_rank(v, 100.0), 10.0);
  EXPECT_EQ(fcs::percentile_nearest_rank(v, 1.0), 1.0);
  EXPECT_EQ(fcs::percentile_nearest_rank({7.0}, 50.0), 7.0);
  EXPECT_TRUE(std::isnan(fcs::percentile_nearest_rank({}, 50.0)));
}
