// Actuator chain (SPEC §4): dead zone (eq. 7), backlash (eq. 10), rate and position limits,
// the order of the chain and the fault plug points.
#include "fcs/actuator.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

namespace fcs {
namespace {

using test::paper_limits;

// A5 presets, from SPEC (not from config).
ActuatorPreset dead_zone_preset() {
  ActuatorPreset p;
  p.kind = NonlinearityKind::kDeadZone;
  p.slope = 1.12;
  p.deadzone_right_rad = 0.025;
  p.deadzone_left_rad = 0.025;
  return p;
}
ActuatorPreset backlash_preset() {
  ActuatorPreset p;
  p.kind = NonlinearityKind::kBacklash;
  p.slope = 1.25;
  p.backlash_right_rad = 1.0 / 57.3;
  p.backlash_left_rad = -1.0 / 57.3;
  p.backlash_initial_output_rad = 0.0;
  return p;
}
ActuatorPreset none_preset(double slope = 1.0) {
  ActuatorPreset p;
  p.kind = NonlinearityKind::kNone;
  p.slope = slope;
  return p;
}
SurfaceLimits wide_limits() {
  SurfaceLimits l;
  l.position_min_rad = -1e6;
  l.position_max_rad = 1e6;
  l.rate_limit_rad_s = 1e12;
  return l;
}

// ---------------------------------------------------------------- dead zone, eq. 7

TEST(DeadZone, ExactlyZeroInsideTheBand) {
  // Asymmetric band so that swapped z_r / z_l are caught: band is (-z_l, z_r) = (-0.04, 0.025).
  const double phi = 1.12, zr = 0.025, zl = 0.04;
  for (int i = 1; i < 1000; ++i) {
    const double u = -zl + (zr + zl) * i / 1000.0;  // strictly inside
    ASSERT_EQ(dead_zone(u, phi, zr, zl), 0.0) << "u = " << u;
  }
  EXPECT_EQ(dead_zone(0.0, phi, zr, zl), 0.0);
  EXPECT_EQ(dead_zone(std::nextafter(zr, 0.0), phi, zr, zl), 0.0);
  EXPECT_EQ(dead_zone(std::nextafter(-zl, 0.0), phi, zr, zl), 0.0);
}

TEST(DeadZone, SlopePhiOutsideTheBand) {
  const double phi = 1.12, zr = 0.025, zl = 0.04;
  for (int i = 0; i <= 200; ++i) {
    const double d = 1e-3 + 0.5 * i / 200.0;
    const double up = zr + d, down = -zl - d;
    EXPECT_NEAR(dead_zone(up, phi, zr, zl), phi * (up - zr), 1e-15);
    EXPECT_NEAR(dead_zone(down, phi, zr, zl), phi * (down + zl), 1e-15);
    // Finite-difference slope is phi on both sides (the function is affine there).
    const double h = 1e-4;
    EXPECT_NEAR((dead_zone(up + h, phi, zr, zl) - dead_zone(up, phi, zr, zl)) / h, phi, 1e-9);
    EXPECT_NEAR((dead_zone(down, phi, zr, zl) - dead_zone(down - h, phi, zr, zl)) / h, phi, 1e-9);
  }
  // Sign: positive beyond z_r, negative beyond -z_l.
  EXPECT_GT(dead_zone(0.1, phi, zr, zl), 0.0);
  EXPECT_LT(dead_zone(-0.1, phi, zr, zl), 0.0);
}

TEST(DeadZone, ContinuousAtTheBandEdges) {
  const double phi = 1.12, zr = 0.025, zl = 0.04;
  EXPECT_NEAR(dead_zone(zr, phi, zr, zl), 0.0, 1e-17);
  EXPECT_NEAR(dead_zone(-zl, phi, zr, zl), 0.0, 1e-17);
  for (double eps : {1e-3, 1e-6, 1e-9, 1e-12}) {
    // |f(edge +- eps)| <= phi * eps: no jump at either edge.
    EXPECT_LE(std::abs(dead_zone(zr + eps, phi, zr, zl)), phi * eps * (1 + 1e-9));
    EXPECT_LE(std::abs(dead_zone(zr - eps, phi, zr, zl)), phi * eps * (1 + 1e-9));
    EXPECT_LE(std::abs(dead_zone(-zl + eps, phi, zr, zl)), phi * eps * (1 + 1e-9));
    EXPECT_LE(std::abs(dead_zone(-zl - eps, phi, zr, zl)), phi * eps * (1 + 1e-9));
  }
}

TEST(DeadZone, PaperPresetValues) {
  // A5 / eq. 48: gamma = 1.12 (u - 0.025) for u >= 0.025.
  EXPECT_NEAR(dead_zone(0.1, 1.12, 0.025, 0.025), 1.12 * 0.075, 1e-15);
  EXPECT_NEAR(dead_zone(-0.1, 1.12, 0.025, 0.025), -1.12 * 0.075, 1e-15);
  EXPECT_EQ(dead_zone(0.02, 1.12, 0.025, 0.025), 0.0);
}

// ---------------------------------------------------------------- backlash, eq. 10

// Independent reference: the play operator. The output may only move when the input pushes it,
// and then sits on phi (u - Z_r) (pushed up) or phi (u - Z_l) (pushed down).
double play(double gamma_prev, double u, double phi, double zr, double zl) {
  return std::clamp(gamma_prev, phi * (u - zr), phi * (u - zl));
}

// 0 -> +A -> -A -> +A ... in steps of du = A / n, half_cycles legs. Each sample is an integer
// multiple of du (not an accumulated sum), so the peaks are exact and every cycle closes.
std::vector<double> triangle(int n, double du, int half_cycles) {
  std::vector<double> u;
  int m = 0;
  u.push_back(0.0);
  int target = n;
  for (int c = 0; c < half_cycles; ++c) {
    const int dir = target > m ? 1 : -1;
    while (m != target) {
      m += dir;
      u.push_back(m * du);
    }
    target = -target;
  }
  return u;
}

TEST(Backlash, StartsAtZero) {
  const auto p = backlash_preset();
  Backlash b(p.slope, p.backlash_right_rad, p.backlash_left_rad, 0.0);
  EXPECT_EQ(b.output(), 0.0);
  EXPECT_EQ(b.step(0.0), 0.0);
  // Anything inside the initial gap [Z_l, Z_r] keeps the output at 0.
  EXPECT_EQ(b.step(0.5 / 57.3), 0.0);
  EXPECT_EQ(b.step(-0.5 / 57.3), 0.0);

  ActuatorChannel ch(paper_limits()[0], p);
  EXPECT_EQ(ch.output(), 0.0);
  EXPECT_EQ(ch.step(0.0, 0.0, 1e-3).output_rad, 0.0);
}

TEST(Backlash, FollowsThePlayOperatorUnderATriangle) {
  const double phi = 1.25, zr = 1.0 / 57.3, zl = -1.0 / 57.3;
  Backlash b(phi, zr, zl, 0.0);
  const auto u = triangle(2000, 1e-4, 5);  // A = 0.2 rad
  double ref = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    ref = play(ref, u[k], phi, zr, zl);
    const double got = b.step(u[k]);
    ASSERT_NEAR(got, ref, 1e-12) << "k = " << k << " u = " << u[k];
    ASSERT_EQ(got, b.output());
  }
}

TEST(Backlash, TracesAHysteresisLoop) {
  const double phi = 1.25, zr = 1.0 / 57.3, zl = -1.0 / 57.3, A = 0.2, du = 1e-4;
  Backlash b(phi, zr, zl, 0.0);
  const auto u = triangle(2000, du, 5);
  std::vector<double> g;
  for (double x : u) g.push_back(b.step(x));

  // Extremes of the loop: phi (A - Z_r) at the top, phi (-A - Z_l) at the bottom.
  const double top = phi * (A - zr), bottom = phi * (-A - zl);
  EXPECT_NEAR(*std::max_element(g.begin(), g.end()), top, 1e-12);
  EXPECT_NEAR(*std::min_element(g.begin(), g.end()), bottom, 1e-12);

  // At u = 0 the rising branch sits at phi (0 - Z_r) < 0, the falling branch at phi (0 - Z_l) > 0.
  std::vector<double> rising_at_zero, falling_at_zero;
  for (std::size_t k = 1; k < u.size(); ++k) {
    if (std::abs(u[k]) < 0.5 * du && k > 2500) {  // after the first quarter cycle
      (u[k] > u[k - 1] ? rising_at_zero : falling_at_zero).push_back(g[k]);
    }
  }
  ASSERT_FALSE(rising_at_zero.empty());
  ASSERT_FALSE(falling_at_zero.empty());
  for (double v : rising_at_zero) EXPECT_NEAR(v, -phi * zr, 1e-9);
  for (double v : falling_at_zero) EXPECT_NEAR(v, -phi * zl, 1e-9);

  // Enclosed area of one steady cycle: a parallelogram, horizontal width (Z_r - Z_l),
  // height phi (2A - (Z_r - Z_l)). Trapezoid rule over one full cycle (from the first +A peak).
  const std::size_t first_peak = 2000;  // the first +A
  const std::size_t cycle = 8000;       // +A -> -A -> +A
  ASSERT_EQ(u[first_peak], 2000 * du);
  ASSERT_LT(first_peak + cycle, u.size());
  double loop = 0.0;
  for (std::size_t k = first_peak; k < first_peak + cycle; ++k) loop += 0.5 * (g[k] + g[k + 1]) * (u[k + 1] - u[k]);
  const double area = (zr - zl) * phi * (2 * A - (zr - zl));
  // Trapezoid error on a piecewise-linear loop: a few du-wide slivers of height <= phi du.
  EXPECT_NEAR(std::abs(loop), area, 8 * phi * du * du + 1e-3 * area);
}

TEST(Backlash, HoldsInsideTheGapOnReversal) {
  const double phi = 1.25, zr = 1.0 / 57.3, zl = -1.0 / 57.3;
  Backlash b(phi, zr, zl, 0.0);
  double u = 0.0;
  for (; u < 0.1; u += 1e-4) b.step(u);
  const double peak = b.step(0.1);
  EXPECT_NEAR(peak, phi * (0.1 - zr), 1e-12);
  // Reverse by less than the gap width Z_r - Z_l: the output must not move at all.
  const double gap = zr - zl;
  for (int i = 1; i < 100; ++i) {
    const double ui = 0.1 - gap * i / 100.0;
    ASSERT_EQ(b.step(ui), peak) << "reversal by " << gap * i / 100.0;
  }
  // Wiggle inside the gap: still held.
  for (int i = 0; i < 50; ++i) ASSERT_EQ(b.step(0.1 - gap * (0.2 + 0.6 * (i % 2))), peak);
  // Past the gap the output follows the falling branch phi (u - Z_l).
  const double beyond = 0.1 - gap - 0.01;
  EXPECT_NEAR(b.step(beyond), phi * (beyond - zl), 1e-12);
  EXPECT_LT(b.output(), peak);
}

TEST(Backlash, ResetSetsTheMemory) {
  Backlash b(1.25, 0.02, -0.02, 0.0);
  Backlash wide(1.25, 0.05, -0.05, 0.0);
  wide.reset(0.1);
  EXPECT_EQ(wide.output(), 0.1);
  // 0.1 lies inside [phi (u - Z_r), phi (u - Z_l)] = [0.0625, 0.1875] for u = 0.1: held.
  EXPECT_EQ(wide.step(0.1), 0.1);
  b.reset(-0.3);
  EXPECT_EQ(b.output(), -0.3);
}

// ---------------------------------------------------------------- rate and position limits

struct LimitCase {
  const char* name;
  ActuatorPreset preset;
};

class ChannelLimits : public ::testing::TestWithParam<int> {};

TEST_P(ChannelLimits, NeverExceededForRandomAndExtremeCommands) {
  const int surface = GetParam();
  const SurfaceLimits lim = paper_limits()[static_cast<std::size_t>(surface)];
  const double dt = 1e-3;
  const double max_step = lim.rate_limit_rad_s * dt;
  const double big = std::numeric_limits<double>::max();
  const double inf = std::numeric_limits<double>::infinity();
  for (const LimitCase& c : {LimitCase{"none", none_preset()}, LimitCase{"deadzone", dead_zone_preset()},
                             LimitCase{"backlash", backlash_preset()}, LimitCase{"none_slope2", none_preset(2.0)}}) {
    SCOPED_TRACE(c.name);
    ActuatorChannel ch(lim, c.preset);
    std::mt19937_64 rng(1234 + static_cast<unsigned>(surface));
    std::uniform_real_distribution<double> small(-2.0, 2.0);
    std::uniform_int_distribution<int> pick(0, 9);
    double prev_cmd = 0.0;
    for (int k = 0; k < 20000; ++k) {
      double u;
      switch (pick(rng)) {
        case 0:
          u = (k % 2 ? 1.0 : -1.0) * 1e6;
          break;  // huge steps, alternating
        case 1:
          u = (k % 3 ? big : -big);
          break;  // the largest doubles
        case 2:
          u = (k % 2 ? inf : -inf);
          break;  // infinities
        case 3:
          u = lim.position_max_rad + 1e-3;
          break;  // just outside
        case 4:
          u = lim.position_min_rad - 1e-3;
          break;
        default:
          u = small(rng);
          break;
      }
      const ActuatorStepReport rep = ch.step(u, k * dt, dt);
      ASSERT_TRUE(std::isfinite(rep.command_rad)) << "k = " << k;
      ASSERT_TRUE(std::isfinite(rep.output_rad)) << "k = " << k;
      ASSERT_LE(std::abs(rep.command_rad - prev_cmd), max_step * (1 + 1e-12)) << "k = " << k << " u = " << u;
      ASSERT_GE(rep.command_rad, lim.position_min_rad) << "k = " << k;
      ASSERT_LE(rep.command_rad, lim.position_max_rad) << "k = " << k;
      ASSERT_GE(rep.output_rad, lim.position_min_rad) << "k = " << k;
      ASSERT_LE(rep.output_rad, lim.position_max_rad) << "k = " << k;
      ASSERT_EQ(rep.output_rad, ch.output());
      ASSERT_EQ(rep.command_rad, ch.previous_command());
      prev_cmd = rep.command_rad;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(PaperSurfaces, ChannelLimits, ::testing::Range(0, kSurfaces),
                         [](const ::testing::TestParamInfo<int>& param_info) {
                           return std::string(kSurfaceNames[static_cast<std::size_t>(param_info.param)]);
                         });

TEST(ActuatorChannel, HugeStepRampsAtTheRateLimit) {
  const SurfaceLimits lim = paper_limits()[2];  // pitch flap: 50 deg/s, +-30 deg
  const double dt = 1e-3, step = lim.rate_limit_rad_s * dt;
  ActuatorChannel ch(lim, none_preset());
  // Stay one step clear of the limit so that rounding in the ramp cannot touch it.
  const int n_ramp = static_cast<int>(std::floor(lim.position_max_rad / step)) - 1;
  for (int k = 1; k <= n_ramp; ++k) {
    const auto rep = ch.step(1e9, k * dt, dt);
    ASSERT_NEAR(rep.command_rad, k * step, 1e-12 * k) << "k = " << k;
    ASSERT_NEAR(rep.output_rad, k * step, 1e-12 * k);
    ASSERT_TRUE(rep.rate_limited);
    ASSERT_FALSE(rep.position_limited);
  }
  // Then it reaches the upper limit and sits there.
  for (int k = 0; k < 3; ++k) ch.step(1e9, 1.0, dt);
  for (int k = 0; k < 10; ++k) {
    const auto rep = ch.step(1e9, 1.0, dt);
    EXPECT_EQ(rep.command_rad, lim.position_max_rad);
    EXPECT_EQ(rep.output_rad, lim.position_max_rad);
    EXPECT_TRUE(rep.position_limited);
  }
  // A command reversal is rate limited too: one step down by exactly rho dt.
  const auto rep = ch.step(-1e9, 1.0, dt);
  EXPECT_NEAR(rep.command_rad, lim.position_max_rad - step, 1e-15);
  EXPECT_TRUE(rep.rate_limited);
}

TEST(ActuatorChannel, SmallCommandsPassUnlimited) {
  const SurfaceLimits lim = paper_limits()[0];
  ActuatorChannel ch(lim, none_preset());
  const auto rep = ch.step(0.5 * lim.rate_limit_rad_s * 1e-3, 0.0, 1e-3);
  EXPECT_EQ(rep.command_rad, 0.5 * lim.rate_limit_rad_s * 1e-3);
  EXPECT_EQ(rep.output_rad, rep.command_rad);
  EXPECT_FALSE(rep.rate_limited);
  EXPECT_FALSE(rep.position_limited);
}

TEST(ActuatorChannel, AmtStaysInsideZeroToSixtyDegrees) {
  for (int s : {3, 4}) {
    const SurfaceLimits lim = paper_limits()[static_cast<std::size_t>(s)];
    ASSERT_EQ(lim.position_min_rad, 0.0);
    ActuatorChannel ch(lim, none_preset());
    // Negative commands: the surface cannot go below 0.
    for (int k = 0; k < 100; ++k) {
      const auto rep = ch.step(-0.3, k * 1e-3, 1e-3);
      ASSERT_EQ(rep.command_rad, 0.0);
      ASSERT_EQ(rep.output_rad, 0.0);
      ASSERT_TRUE(rep.position_limited);
    }
    // Large positive: climbs at 150 deg/s to 60 deg (0.4 s) and stays.
    for (int k = 0; k < 1000; ++k) {
      const auto rep = ch.step(10.0, k * 1e-3, 1e-3);
      ASSERT_LE(rep.output_rad, 60.0 * kRadPerDeg);
      ASSERT_GE(rep.output_rad, 0.0);
    }
    EXPECT_NEAR(ch.output(), 60.0 * kRadPerDeg, 1e-15);
  }
}

TEST(ActuatorBank, LimitsPerSurfaceNeverExceeded) {
  const auto lim = paper_limits();
  const double dt = 1e-3;
  for (const ActuatorPreset& preset : {none_preset(), dead_zone_preset(), backlash_preset()}) {
    ActuatorBank bank(lim, preset);
    std::mt19937_64 rng(99);
    std::normal_distribution<double> n(0.0, 1.0);
    std::uniform_int_distribution<int> pick(0, 4);
    SurfaceVector prev_cmd = SurfaceVector::Zero();
    for (int k = 0; k < 10000; ++k) {
      SurfaceVector u;
      for (int i = 0; i < kSurfaces; ++i) u[i] = pick(rng) == 0 ? 1e8 * n(rng) : n(rng);
      std::array<ActuatorStepReport, kSurfaces> rep{};
      const SurfaceVector g = bank.step(u, k * dt, dt, &rep);
      ASSERT_EQ(g, bank.output());
      for (int i = 0; i < kSurfaces; ++i) {
        const auto& L = lim[static_cast<std::size_t>(i)];
        const auto& r = rep[static_cast<std::size_t>(i)];
        ASSERT_GE(g[i], L.position_min_rad) << kSurfaceNames[static_cast<std::size_t>(i)] << " k = " << k;
        ASSERT_LE(g[i], L.position_max_rad) << kSurfaceNames[static_cast<std::size_t>(i)] << " k = " << k;
        ASSERT_EQ(r.output_rad, g[i]);
        ASSERT_LE(std::abs(r.command_rad - prev_cmd[i]), L.rate_limit_rad_s * dt * (1 + 1e-12))
            << kSurfaceNames[static_cast<std::size_t>(i)] << " k = " << k;
        prev_cmd[i] = r.command_rad;
      }
    }
  }
  // Reports are optional.
  ActuatorBank bank(lim, none_preset());
  const SurfaceVector g = bank.step(SurfaceVector::Constant(1.0), 0.0, dt);
  for (int i = 0; i < kSurfaces; ++i) EXPECT_NEAR(g[i], lim[static_cast<std::size_t>(i)].rate_limit_rad_s * dt, 1e-15);
  EXPECT_EQ(bank.channel(2).limits().rate_limit_rad_s, lim[2].rate_limit_rad_s);
}

// ---------------------------------------------------------------- the chain's order (SPEC §4)

TEST(ActuatorChain, RateLimitActsOnTheCommandBeforeTheDeadZone) {
  const SurfaceLimits lim = paper_limits()[0];  // +-30 deg, 150 deg/s
  const ActuatorPreset p = dead_zone_preset();
  const double dt = 1e-3, step = lim.rate_limit_rad_s * dt;  // 2.618e-3 rad < z_r = 0.025
  ActuatorChannel ch(lim, p);
  // Command 0.5 rad from rest. The command ramps at rho dt; gamma is the dead zone of the ramp.
  // (Were the rate limit applied to gamma instead, gamma_1 would be rho dt, not 0.)
  for (int k = 1; k <= 400; ++k) {
    const auto rep = ch.step(0.5, k * dt, dt);
    const double cmd = std::min(k * step, 0.5);
    const double gamma = std::min(p.slope * std::max(cmd - p.deadzone_right_rad, 0.0), lim.position_max_rad);
    ASSERT_NEAR(rep.command_rad, cmd, 1e-12) << "k = " << k;
    ASSERT_NEAR(rep.output_rad, gamma, 1e-12) << "k = " << k;
    if (k * step < p.deadzone_right_rad) {
      ASSERT_EQ(rep.output_rad, 0.0) << "k = " << k;
    }
  }
  // The command settled at 0.5 rad (inside the position limits); phi (0.5 - 0.025) = 0.532 rad is
  // above 30 deg = 0.5236 rad, so gamma is clipped to the limit after the nonlinearity (step 5).
  EXPECT_NEAR(ch.previous_command(), 0.5, 1e-12);
  EXPECT_EQ(ch.output(), lim.position_max_rad);
  EXPECT_TRUE(ch.step(0.5, 1.0, dt).position_limited);
}

TEST(ActuatorChain, RateLimitActsOnTheCommandNotOnGamma) {
  // slope 2, no nonlinearity: gamma = 2 u. If the rate limit acted on gamma, gamma_1 = rho dt.
  SurfaceLimits lim = wide_limits();
  lim.rate_limit_rad_s = 1.0;
  ActuatorChannel ch(lim, none_preset(2.0));
  const auto rep = ch.step(10.0, 0.0, 1e-3);
  EXPECT_NEAR(rep.command_rad, 1e-3, 1e-15);
  EXPECT_NEAR(rep.output_rad, 2e-3, 1e-15);
}

TEST(ActuatorChain, PositionClipOfTheCommandComesBeforeTheNonlinearity) {
  // slope 0.5: command 1 rad is clipped to 30 deg (step 3), then gamma = 0.5 * 30 deg.
  // Nonlinearity first would give 0.5 rad (inside the limits), which is different.
  SurfaceLimits lim = paper_limits()[0];
  lim.rate_limit_rad_s = 1e12;
  ActuatorChannel ch(lim, none_preset(0.5));
  const auto rep = ch.step(1.0, 0.0, 1e-3);
  EXPECT_EQ(rep.command_rad, lim.position_max_rad);
  EXPECT_NEAR(rep.output_rad, 0.5 * lim.position_max_rad, 1e-15);
  EXPECT_TRUE(rep.position_limited);
}

TEST(ActuatorChain, BacklashActsOnTheRateLimitedCommand) {
  SurfaceLimits lim = paper_limits()[0];
  const ActuatorPreset p = backlash_preset();
  const double dt = 1e-3, step = lim.rate_limit_rad_s * dt;
  ActuatorChannel ch(lim, p);
  double ref = 0.0;
  for (int k = 1; k <= 300; ++k) {
    const double u = (k <= 150) ? 1.0 : -1.0;  // hard reversal
    const auto rep = ch.step(u, k * dt, dt);
    const double cmd = (k <= 150) ? k * step : (300 - k) * step;
    ref = std::clamp(play(ref, cmd, p.slope, p.backlash_right_rad, p.backlash_left_rad), lim.position_min_rad,
                     lim.position_max_rad);
    ASSERT_NEAR(rep.command_rad, cmd, 1e-12) << "k = " << k;
    ASSERT_NEAR(rep.output_rad, ref, 1e-12) << "k = " << k;
  }
}

TEST(ActuatorChain, NoNonlinearityIsPhiTimesU) {
  ActuatorChannel ch(wide_limits(), none_preset(1.12));
  EXPECT_NEAR(ch.step(0.3, 0.0, 1e-3).output_rad, 1.12 * 0.3, 1e-15);
  EXPECT_NEAR(ch.step(-0.2, 0.001, 1e-3).output_rad, -1.12 * 0.2, 1e-15);
}

TEST(ActuatorChain, FirstOrderLagApproachesTheTarget) {
  ActuatorPreset p = none_preset();
  p.lag_time_constant_s = 0.05;
  ActuatorChannel ch(wide_limits(), p);
  const double dt = 1e-3, target = 0.2;
  double prev = 0.0;
  for (int k = 1; k <= 250; ++k) {
    const double y = ch.step(target, k * dt, dt).output_rad;
    ASSERT_GT(y, prev) << "k = " << k;    // monotone approach
    ASSERT_LT(y, target) << "k = " << k;  // never overshoots
    prev = y;
    if (k == 50) {
      EXPECT_NEAR(y, target * (1 - std::exp(-1.0)), 0.02 * target);  // t = tau
    }
  }
  EXPECT_NEAR(prev, target * (1 - std::exp(-5.0)), 0.01 * target);  // t = 5 tau
}

// ---------------------------------------------------------------- fault plug points (steps 1, 6)

struct Calls {
  int on_command = 0, rate_scale = 0, on_output = 0;
  std::vector<double> command_in, output_in;
  std::vector<FaultContext> ctx;
};

class RecordingFault : public FaultStage {
 public:
  RecordingFault(Calls* calls, double replace_command, double scale, double output_shift)
      : calls_(calls), replace_(replace_command), scale_(scale), shift_(output_shift) {}
  double on_command(double u_rad, const FaultContext& c) override {
    ++calls_->on_command;
    calls_->command_in.push_back(u_rad);
    calls_->ctx.push_back(c);
    return replace_;
  }
  double rate_limit_scale(const FaultContext&) override {
    ++calls_->rate_scale;
    return scale_;
  }
  double on_output(double gamma_rad, const FaultContext&) override {
    ++calls_->on_output;
    calls_->output_in.push_back(gamma_rad);
    return gamma_rad + shift_;
  }

 private:
  Calls* calls_;
  double replace_, scale_, shift_;
};

TEST(FaultStagePlug, StepsOneAndSixAndRateScaleAreCalledInPlace) {
  const SurfaceLimits lim = paper_limits()[0];  // +-30 deg, 150 deg/s
  const double dt = 1e-3;
  Calls calls;
  ActuatorChannel ch(lim, none_preset(1.2));
  // Step 1 replaces any command by 0.5 rad (inside +-30 deg); the rate limit is halved; step 6
  // subtracts 0.01 rad. 1.2 * 0.5 = 0.6 rad is above 30 deg, so step 5 clips before step 6.
  ch.set_fault_stage(std::make_unique<RecordingFault>(&calls, 0.5, 0.5, -0.01));
  ASSERT_NE(ch.fault_stage(), nullptr);
  const double step = 0.5 * lim.rate_limit_rad_s * dt;
  double prev_cmd = 0.0, prev_out = 0.0;
  for (int k = 1; k <= 800; ++k) {
    const double t = k * dt;
    const auto rep = ch.step(-0.3, t, dt);                             // the fault ignores the -0.3
    const double cmd = std::min(k * step, 0.5);                        // step 1 -> 2 (scaled) -> 3
    const double clipped = std::min(1.2 * cmd, lim.position_max_rad);  // step 4 -> 5
    ASSERT_NEAR(rep.command_rad, cmd, 1e-12) << "k = " << k;
    ASSERT_NEAR(calls.output_in.back(), clipped, 1e-12) << "on_output must see the clipped gamma, k = " << k;
    ASSERT_NEAR(rep.output_rad, clipped - 0.01, 1e-12) << "k = " << k;
    ASSERT_EQ(calls.command_in.back(), -0.3);
    const FaultContext& c = calls.ctx.back();
    ASSERT_EQ(c.t_s, t);
    ASSERT_EQ(c.dt_s, dt);
    ASSERT_NE(c.limits, nullptr);
    ASSERT_EQ(c.limits->position_max_rad, lim.position_max_rad);
    ASSERT_EQ(c.limits->rate_limit_rad_s, lim.rate_limit_rad_s);
    ASSERT_NEAR(c.previous_command_rad, prev_cmd, 1e-15);
    ASSERT_NEAR(c.previous_output_rad, prev_out, 1e-15);
    prev_cmd = rep.command_rad;
    prev_out = rep.output_rad;
  }
  EXPECT_EQ(calls.on_command, 800);
  EXPECT_GE(calls.rate_scale, 800);
  EXPECT_EQ(calls.on_output, 800);
  // Removing the stage restores the plain chain.
  ch.set_fault_stage(nullptr);
  EXPECT_EQ(ch.fault_stage(), nullptr);
  const auto rep = ch.step(ch.previous_command(), 1.0, dt);
  EXPECT_NEAR(rep.output_rad, std::min(1.2 * ch.previous_command(), lim.position_max_rad), 1e-12);
}

TEST(FaultStagePlug, DefaultStageChangesNothing) {
  const SurfaceLimits lim = paper_limits()[1];
  ActuatorChannel plain(lim, dead_zone_preset());
  ActuatorChannel with_default(lim, dead_zone_preset());
  with_default.set_fault_stage(std::make_unique<FaultStage>());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    const double u = d(rng);
    ASSERT_EQ(plain.step(u, k * 1e-3, 1e-3).output_rad, with_default.step(u, k * 1e-3, 1e-3).output_rad);
  }
}

}  // namespace
}  // namespace fcs

// ---------------------------------------------------------------- joining a running loop (docs/RESILIENCE.md)
namespace fcs {
namespace {

TEST(CommandHolding, InvertsEachNonlinearityAtRest) {
  // The command that holds gamma, run through the chain at rest, gives gamma back.
  for (const ActuatorPreset& p : {dead_zone_preset(), backlash_preset(), none_preset(1.12)}) {
    for (double gamma : {-0.3, -0.05, -1e-3, 0.0, 2e-3, 0.07, 0.4}) {
      const double u = command_holding(p, gamma);
      ActuatorChannel c(wide_limits(), p);
      c.start_at_rest(u);
      EXPECT_NEAR(c.output(), gamma, 1e-14) << "kind " << static_cast<int>(p.kind) << " gamma " << gamma;
      EXPECT_DOUBLE_EQ(c.previous_command(), u);
      // And it stays there when commanded u again (the backlash holds inside its gap).
      EXPECT_NEAR(c.step(u, 0.0, 1e-3).output_rad, gamma, 1e-14);
    }
  }
  // Dead zone: the band edge on gamma's side (eq. 7); zero inside the band holds zero.
  const ActuatorPreset dz = dead_zone_preset();
  EXPECT_DOUBLE_EQ(command_holding(dz, 0.112), 0.1 + 0.025);
  EXPECT_DOUBLE_EQ(command_holding(dz, -0.112), -0.1 - 0.025);
  EXPECT_DOUBLE_EQ(command_holding(dz, 0.0), 0.0);
}

TEST(StartAtRest, NoJumpFromWhereTheSurfaceIs) {
  // A chain started at rest at u moves from there at its rate limit, not from the initial state.
  const SurfaceLimits l = paper_limits()[0];
  ActuatorChannel c(l, dead_zone_preset());
  const double u = 0.2;
  c.start_at_rest(u);
  const double gamma0 = c.output();
  EXPECT_NEAR(gamma0, 1.12 * (0.2 - 0.025), 1e-15);
  const ActuatorStepReport r = c.step(-0.5, 0.0, 1e-3);  // a command far away: rate-limited from u
  EXPECT_NEAR(r.command_rad, u - l.rate_limit_rad_s * 1e-3, 1e-15);
  EXPECT_TRUE(r.rate_limited);
  // Beyond the position limits: clipped there.
  c.start_at_rest(10.0);
  EXPECT_DOUBLE_EQ(c.previous_command(), l.position_max_rad);
  EXPECT_LE(c.output(), l.position_max_rad);
}

}  // namespace
}  // namespace fcs
