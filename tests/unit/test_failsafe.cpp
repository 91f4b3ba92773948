// FailsafeMonitor (SPEC §9): hold the last command after a missed deadline, then slew each surface
// to its fail-safe position at its rate limit, resume when commands return.
#include "fcs/failsafe.hpp"

#include "test_support.hpp"

#include <cmath>

namespace fcs {
namespace {

constexpr double kDt = 0.001;
constexpr double kHold = 0.05;

class FailsafeTest : public ::testing::Test {
 protected:
  FailsafeTest() : limits_(test::paper_limits()), monitor_(limits_, kHold) {}

  // A command with every surface deflected, AMTs inside their [0, 60] deg travel.
  static SurfaceVector deflected() { return (SurfaceVector() << 20.0, -25.0, 10.0, 40.0, 5.0).finished() * kRadPerDeg; }

  // Runs the monitor as the actuator_bank does: deadline missed at t_miss, one tick per dt
  // from there; the chain follows the command exactly (rate limit equal to the monitor's).
  int ticks_to_failsafe(double t_miss, SurfaceVector start, int max_ticks) {
    monitor_.on_deadline_missed(t_miss);
    SurfaceVector previous = start;
    for (int n = 1; n <= max_ticks; ++n) {
      const double now = t_miss + n * kDt;
      monitor_.update(now);
      if (!monitor_.drives_surfaces()) continue;
      const SurfaceVector u = monitor_.command(now, kDt, previous);
      for (int i = 0; i < kSurfaces; ++i) {
        const double step = std::abs(u[i] - previous[i]);
        EXPECT_LE(step, limits_[static_cast<std::size_t>(i)].rate_limit_rad_s * kDt * (1 + 1e-12))
            << "surface " << i << " moved faster than its rate limit";
        // Never past the fail-safe position: the distance to it only shrinks.
        EXPECT_LE(std::abs(u[i] - monitor_.failsafe_positions()[i]),
                  std::abs(previous[i] - monitor_.failsafe_positions()[i]));
      }
      previous = u;
      if (monitor_.phase() == FailsafePhase::kAtFailsafe) {
        EXPECT_EQ(previous, monitor_.failsafe_positions());
        return n;
      }
    }
    return -1;
  }

  std::array<SurfaceLimits, kSurfaces> limits_;
  FailsafeMonitor monitor_;
};

TEST_F(FailsafeTest, NormalUntilADeadlineIsMissed) {
  EXPECT_EQ(monitor_.phase(), FailsafePhase::kNormal);
  EXPECT_FALSE(monitor_.on_command(deflected(), 1.0));
  EXPECT_FALSE(monitor_.active());
  EXPECT_FALSE(monitor_.drives_surfaces());
  EXPECT_EQ(monitor_.command(1.001, kDt, SurfaceVector::Zero()), deflected());
  EXPECT_DOUBLE_EQ(monitor_.last_command_s(), 1.0);
}

TEST_F(FailsafeTest, HoldsForTheHoldTimeThenSlews) {
  monitor_.on_command(deflected(), 1.0);
  monitor_.on_deadline_missed(1.005);
  EXPECT_EQ(monitor_.phase(), FailsafePhase::kHolding);
  EXPECT_TRUE(monitor_.active());
  monitor_.update(1.005 + kHold * 0.99);
  EXPECT_EQ(monitor_.phase(), FailsafePhase::kHolding);
  EXPECT_FALSE(monitor_.drives_surfaces()) << "holding leaves the surfaces where the last command put them";
  EXPECT_EQ(monitor_.command(1.04, kDt, deflected()), deflected());
  monitor_.update(1.005 + kHold);
  EXPECT_EQ(monitor_.phase(), FailsafePhase::kSlewing);
  EXPECT_TRUE(monitor_.drives_surfaces());
  EXPECT_DOUBLE_EQ(monitor_.phase_started_s(), 1.005 + kHold);
}

TEST_F(FailsafeTest, ARepeatedMissDoesNotRestartTheHold) {
  monitor_.on_deadline_missed(2.0);
  monitor_.on_deadline_missed(2.03);     // Fast DDS reports every missed period
  monitor_.update(2.0 + kHold + 0.001);  // a restarted hold would last until 2.08
  EXPECT_EQ(monitor_.phase(), FailsafePhase::kSlewing);
}

TEST_F(FailsafeTest, SlewsAtTheRateLimitOntoTheFailsafePositions) {
  monitor_.on_command(deflected(), 0.0);
  const int ticks = ticks_to_failsafe(0.005, deflected(), 5000);
  ASSERT_GT(ticks, 0);
  // The slowest surface sets the time (left AMT: 40 deg at 150 deg/s), after the hold.
  double slowest_s = 0.0;
  for (int i = 0; i < kSurfaces; ++i) {
    slowest_s = std::max(slowest_s, std::abs(deflected()[i]) / limits_[static_cast<std::size_t>(i)].rate_limit_rad_s);
  }
  EXPECT_NEAR(slowest_s, 40.0 / 150.0, 1e-12);
  const int expected = static_cast<int>(std::round(kHold / kDt)) + static_cast<int>(std::ceil(slowest_s / kDt));
  EXPECT_NEAR(ticks, expected, 1);
}

TEST_F(FailsafeTest, ASurfaceThatCannotReachItsFailsafePositionGoesToTheNearestEnd) {
  limits_[3].failsafe_position_rad = -10.0 * kRadPerDeg;  // left AMT travels [0, 60] deg
  FailsafeMonitor monitor(limits_, kHold);
  EXPECT_DOUBLE_EQ(monitor.failsafe_positions()[3], 0.0);
}

TEST_F(FailsafeTest, CommandsReturningEndTheEpisode) {
  monitor_.on_command(deflected(), 0.0);
  ASSERT_GT(ticks_to_failsafe(0.005, deflected(), 5000), 0);
  EXPECT_TRUE(monitor_.on_command(SurfaceVector::Zero(), 1.0)) << "the first command after fail-safe ends it";
  EXPECT_EQ(monitor_.phase(), FailsafePhase::kNormal);
  EXPECT_FALSE(monitor_.on_command(SurfaceVector::Zero(), 1.001));
}

TEST_F(FailsafeTest, RefusesParametersItCannotHonour) {
  EXPECT_THROW(FailsafeMonitor(limits_, -0.01), std::invalid_argument);
  EXPECT_THROW(FailsafeMonitor(limits_, std::nan("")), std::invalid_argument);
  limits_[2].rate_limit_rad_s = 0.0;
  EXPECT_THROW(FailsafeMonitor(limits_, kHold), std::invalid_argument);
}

TEST(FailsafePhaseName, NamesEveryPhase) {
  EXPECT_EQ(failsafe_phase_name(FailsafePhase::kNormal), "normal");
  EXPECT_EQ(failsafe_phase_name(FailsafePhase::kHolding), "holding");
  EXPECT_EQ(failsafe_phase_name(FailsafePhase::kSlewing), "slewing");
  EXPECT_EQ(failsafe_phase_name(FailsafePhase::kAtFailsafe), "at_failsafe");
}

}  // namespace
}  // namespace fcs
