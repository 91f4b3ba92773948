// Surface faults (SPEC §4 fault taxonomy): each type's exact effect on one actuator channel, onset at
// the activation time, duration and clear, surface health, refusal of bad parameters (validate_fault,
// schedule_fault) and of bad fault entries in a scenario file (the loader).
#include "fcs/actuator.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/fault.hpp"
#include "fcs/trace.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace fcs {
namespace {

namespace fs = std::filesystem;
using test::paper_limits;

using test::kLeftElevon;
using test::kPitchFlap;
using test::kRightAmt;

// dt and activation times are powers of two, so t_k = k dt is exact and "onset at activation" is
// decided by the fault, not by rounding.
constexpr double kExactDt = 1.0 / 128.0;
constexpr double kOnset = 0.5;  // step 64
constexpr std::int64_t kOnsetStep = 64;

double t_of(std::int64_t k) { return static_cast<double>(k) * kExactDt; }

ActuatorPreset none_preset() {
  ActuatorPreset p;
  p.kind = NonlinearityKind::kNone;
  p.slope = 1.0;
  return p;
}
ActuatorPreset dead_zone_preset() {  // A5
  ActuatorPreset p;
  p.kind = NonlinearityKind::kDeadZone;
  p.slope = 1.12;
  p.deadzone_right_rad = 0.025;
  p.deadzone_left_rad = 0.025;
  return p;
}
ActuatorPreset backlash_preset() {  // A5
  ActuatorPreset p;
  p.kind = NonlinearityKind::kBacklash;
  p.slope = 1.25;
  p.backlash_right_rad = 1.0 / 57.3;
  p.backlash_left_rad = -1.0 / 57.3;
  return p;
}

SurfaceLimits limits_of(int surface) { return paper_limits()[static_cast<std::size_t>(surface)]; }

FaultSpec spec(FaultType type, double activation_s = kOnset, double duration_s = 0.0) {
  FaultSpec s;
  s.type = type;
  s.id = std::string("test-") + fault_type_name(type);
  s.activation_s = activation_s;
  s.duration_s = duration_s;
  return s;
}

// A healthy channel and a faulty one driven by the same command sequence; the healthy one is the
// reference for "what the surface would have done".
struct Pair {
  ActuatorChannel healthy, faulty;
  Pair(int surface, const ActuatorPreset& preset, const FaultSpec& f)
      : healthy(limits_of(surface), preset), faulty(limits_of(surface), preset) {
    faulty.set_fault_stage(std::make_unique<SurfaceFault>(f, limits_of(surface)));
  }
  struct Step {
    double t, u, healthy, faulty;
    ActuatorStepReport rep;
  };
  std::vector<Step> run(std::int64_t steps, const std::function<double(double)>& command) {
    std::vector<Step> out;
    for (std::int64_t k = 0; k < steps; ++k) {
      const double t = t_of(k), u = command(t);
      const double h = healthy.step(u, t, kExactDt).output_rad;
      const ActuatorStepReport r = faulty.step(u, t, kExactDt);
      out.push_back({t, u, h, r.output_rad, r});
    }
    return out;
  }
};

// A slow command that stays inside the limits and below every rate limit (0.2 rad/s).
double slow_sine(double t) { return 0.15 * std::sin(1.3 * t) + 0.05; }

// ------------------------------------------------------------------------ names

TEST(FaultNames, RoundTripAndUnknown) {
  const FaultType all[] = {
      FaultType::kStuck,      FaultType::kHardover,        FaultType::kFloat,          FaultType::kLossOfEffectiveness,
      FaultType::kBias,       FaultType::kRateDegradation, FaultType::kDeadzoneGrowth, FaultType::kBacklashGrowth,
      FaultType::kOscillation};
  const char* names[] = {"stuck",      "hardover",         "float",           "loss_of_effectiveness",
                         "bias",       "rate_degradation", "deadzone_growth", "backlash_growth",
                         "oscillation"};
  for (std::size_t i = 0; i < std::size(all); ++i) {
    EXPECT_STREQ(fault_type_name(all[i]), names[i]);
    ASSERT_TRUE(fault_type_from_name(names[i]).has_value()) << names[i];
    EXPECT_EQ(*fault_type_from_name(names[i]), all[i]);
  }
  EXPECT_FALSE(fault_type_from_name("jammed").has_value());
  EXPECT_FALSE(fault_type_from_name("Stuck").has_value());
  EXPECT_FALSE(fault_type_from_name("").has_value());
}

// ------------------------------------------------------------------------ stuck

TEST(StuckFault, FrozenAtTheOutputItHadAtOnset) {
  Pair p(kLeftElevon, none_preset(), spec(FaultType::kStuck));
  const auto steps = p.run(200, slow_sine);
  const double at_onset = steps[kOnsetStep - 1].healthy;  // the surface's position when the fault struck
  for (const auto& s : steps) {
    if (s.t < kOnset) {
      ASSERT_EQ(s.faulty, s.healthy) << "t = " << s.t << ": the fault acted before its activation time";
    } else {
      ASSERT_EQ(s.faulty, at_onset) << "t = " << s.t;
    }
  }
  // The command keeps moving (the chain before step 6 still runs), the output does not.
  EXPECT_NE(steps.back().healthy, at_onset);
  EXPECT_EQ(steps.back().rep.command_rad, steps.back().healthy);
}

TEST(StuckFault, FrozenAtAGivenAngle) {
  FaultSpec f = spec(FaultType::kStuck);
  f.angle_rad = -12.5 * kRadPerDeg;
  Pair p(kLeftElevon, dead_zone_preset(), f);
  for (const auto& s : p.run(200, slow_sine)) {
    if (s.t < kOnset) {
      ASSERT_EQ(s.faulty, s.healthy);
    } else {
      ASSERT_EQ(s.faulty, -12.5 * kRadPerDeg) << "t = " << s.t;
    }
  }
}

TEST(StuckFault, AtTheLimitsIsAccepted) {
  const SurfaceLimits amt = limits_of(kRightAmt);
  for (double a : {amt.position_min_rad, amt.position_max_rad}) {
    FaultSpec f = spec(FaultType::kStuck);
    f.angle_rad = a;
    EXPECT_EQ(validate_fault(f, amt), "") << a;
  }
}

// ------------------------------------------------------------------------ hard-over

// Expected hard-over trajectory: from the command of the step before onset, slew at rho dt per
// step to the target limit, then stay. Uses the chain's own arithmetic (clamp around u_prev).
std::vector<double> slew(double from, double target, const SurfaceLimits& l, int steps) {
  std::vector<double> out;
  double u = from;
  const double d = l.rate_limit_rad_s * kExactDt;
  for (int i = 0; i < steps; ++i) {
    u = std::clamp(std::clamp(target, u - d, u + d), l.position_min_rad, l.position_max_rad);
    out.push_back(u);
  }
  return out;
}

void expect_hardover(int surface, HardoverDirection dir, const std::function<double(double)>& command,
                     bool expect_upper) {
  FaultSpec f = spec(FaultType::kHardover);
  f.hardover = dir;
  Pair p(surface, none_preset(), f);
  const SurfaceLimits l = limits_of(surface);
  const auto steps = p.run(kOnsetStep + 200, command);
  const double target = expect_upper ? l.position_max_rad : l.position_min_rad;
  const std::vector<double> want = slew(steps[kOnsetStep - 1].rep.command_rad, target, l, 200);
  for (std::int64_t k = 0; k < kOnsetStep; ++k) ASSERT_EQ(steps[k].faulty, steps[k].healthy) << "k = " << k;
  for (int i = 0; i < 200; ++i) {
    ASSERT_DOUBLE_EQ(steps[kOnsetStep + i].faulty, want[i]) << "step " << i << " after onset";
  }
  // It reaches the limit and stays there, whatever the command does.
  EXPECT_EQ(steps.back().faulty, target);
  // Every step before reaching the limit moved by exactly the rate limit.
  const double d = l.rate_limit_rad_s * kExactDt;
  double prev = steps[kOnsetStep - 1].rep.command_rad;
  for (int i = 0; i < 200 && want[i] != target; ++i) {
    EXPECT_NEAR(std::abs(want[i] - prev), d, 1e-15);
    EXPECT_TRUE(steps[kOnsetStep + i].rep.rate_limited);
    prev = want[i];
  }
}

TEST(HardoverFault, LatchedUpFromAPositiveCommandAtOnset) {
  expect_hardover(
      kLeftElevon, HardoverDirection::kLatched, [](double) { return 0.01; }, true);
}

TEST(HardoverFault, LatchedDownFromANegativeCommandAtOnset) {
  expect_hardover(
      kLeftElevon, HardoverDirection::kLatched, [](double) { return -0.01; }, false);
}

TEST(HardoverFault, LatchedDirectionDoesNotFollowTheCommandAfterOnset) {
  // Negative at onset, strongly positive afterwards: still heads for the lower limit.
  expect_hardover(
      kPitchFlap, HardoverDirection::kLatched, [](double t) { return t <= kOnset ? -0.02 : 0.4; }, false);
  // Positive at onset, negative afterwards: upper limit.
  expect_hardover(
      kRightAmt, HardoverDirection::kLatched, [](double t) { return t <= kOnset ? 0.05 : -0.4; }, true);
}

TEST(HardoverFault, GivenDirectionOverridesTheCommandSign) {
  expect_hardover(
      kLeftElevon, HardoverDirection::kUpper, [](double) { return -0.2; }, true);
  expect_hardover(
      kLeftElevon, HardoverDirection::kLower, [](double) { return 0.2; }, false);
  expect_hardover(
      kRightAmt, HardoverDirection::kLower, [](double) { return 0.3; }, false);  // AMT lower = 0
}

TEST(HardoverFault, GoesThroughTheNonlinearityLikeAnyCommand) {
  // With the dead zone, the surface ends at clip(phi (hi - z_r)) = hi (1.12 (30 deg - 1.43 deg) > 30 deg).
  FaultSpec f = spec(FaultType::kHardover);
  f.hardover = HardoverDirection::kUpper;
  Pair p(kLeftElevon, dead_zone_preset(), f);
  const auto steps = p.run(kOnsetStep + 100, [](double) { return 0.0; });
  EXPECT_EQ(steps.back().faulty, limits_of(kLeftElevon).position_max_rad);
  EXPECT_EQ(steps.back().rep.command_rad, limits_of(kLeftElevon).position_max_rad);
}

// ------------------------------------------------------------------------ float / loss / bias

TEST(FloatFault, OutputIsZeroFromOnset) {
  Pair p(kLeftElevon, dead_zone_preset(), spec(FaultType::kFloat));
  for (const auto& s : p.run(200, slow_sine)) {
    if (s.t < kOnset) {
      ASSERT_EQ(s.faulty, s.healthy);
    } else {
      ASSERT_EQ(s.faulty, 0.0) << "t = " << s.t;
    }
  }
}

TEST(LossOfEffectivenessFault, OutputScaledByK) {
  for (double k : {0.0, 0.25, 0.5, 0.9, 1.0}) {
    FaultSpec f = spec(FaultType::kLossOfEffectiveness);
    f.factor = k;
    Pair p(kLeftElevon, dead_zone_preset(), f);
    for (const auto& s : p.run(200, slow_sine)) {
      if (s.t < kOnset) {
        ASSERT_EQ(s.faulty, s.healthy);
      } else {
        ASSERT_EQ(s.faulty, k * s.healthy) << "k = " << k << ", t = " << s.t;
      }
    }
  }
}

TEST(BiasFault, OutputPlusB) {
  for (double b : {0.07, -0.03}) {
    FaultSpec f = spec(FaultType::kBias);
    f.bias_rad = b;
    Pair p(kLeftElevon, none_preset(), f);
    for (const auto& s : p.run(200, slow_sine)) {
      if (s.t < kOnset) {
        ASSERT_EQ(s.faulty, s.healthy);
      } else {
        ASSERT_EQ(s.faulty, s.healthy + b) << "b = " << b << ", t = " << s.t;
      }
    }
  }
}

// ------------------------------------------------------------------------ rate degradation

TEST(RateDegradationFault, RateLimitTimesFraction) {
  const double frac = 0.3;
  FaultSpec f = spec(FaultType::kRateDegradation);
  f.factor = frac;
  Pair p(kLeftElevon, none_preset(), f);
  const SurfaceLimits l = limits_of(kLeftElevon);
  // Full-scale square wave: always rate limited.
  const auto steps = p.run(kOnsetStep + 60, [](double t) { return std::fmod(t, 0.5) < 0.25 ? 0.5 : -0.5; });
  for (std::int64_t k = 1; k < static_cast<std::int64_t>(steps.size()); ++k) {
    const double moved = std::abs(steps[k].faulty - steps[k - 1].faulty);
    const double limit = l.rate_limit_rad_s * (steps[k].t >= kOnset ? frac : 1.0) * kExactDt;
    ASSERT_LE(moved, limit * (1 + 1e-12)) << "t = " << steps[k].t;
    if (steps[k].rep.rate_limited) {
      ASSERT_NEAR(moved, limit, 1e-15) << "t = " << steps[k].t;
    }
  }
  // After onset the slew is exactly fraction * rho * dt per step, before it the full rate.
  EXPECT_NEAR(std::abs(steps[kOnsetStep + 10].faulty - steps[kOnsetStep + 9].faulty),
              frac * l.rate_limit_rad_s * kExactDt, 1e-15);
  EXPECT_NEAR(std::abs(steps[kOnsetStep + 10].healthy - steps[kOnsetStep + 9].healthy), l.rate_limit_rad_s * kExactDt,
              1e-15);
}

// ------------------------------------------------------------------------ nonlinearity growth

TEST(DeadzoneGrowthFault, BandWidenedOnBothSides) {
  const double g = 0.03;
  FaultSpec f = spec(FaultType::kDeadzoneGrowth, 0.0);
  f.growth_rad = g;
  const ActuatorPreset dz = dead_zone_preset();
  for (double u : {-0.2, -0.06, -0.0549, -0.03, 0.0, 0.03, 0.0549, 0.06, 0.2}) {
    ActuatorChannel ch(limits_of(kLeftElevon), dz);
    ch.set_fault_stage(std::make_unique<SurfaceFault>(f, limits_of(kLeftElevon)));
    // Approach u slowly enough that the rate limit is not involved.
    double out = 0.0;
    for (int k = 0; k < 40; ++k) out = ch.step(u, t_of(k), kExactDt).output_rad;
    EXPECT_DOUBLE_EQ(out, dead_zone(u, dz.slope, dz.deadzone_right_rad + g, dz.deadzone_left_rad + g)) << "u = " << u;
  }
  // u = 0.05 is outside the healthy band (0.025) but inside the grown one (0.055).
  ActuatorChannel ch(limits_of(kLeftElevon), dz);
  ch.set_fault_stage(std::make_unique<SurfaceFault>(f, limits_of(kLeftElevon)));
  double out = 1.0;
  for (int k = 0; k < 40; ++k) out = ch.step(0.05, t_of(k), kExactDt).output_rad;
  EXPECT_EQ(out, 0.0);
  EXPECT_GT(dead_zone(0.05, dz.slope, dz.deadzone_right_rad, dz.deadzone_left_rad), 0.0);
}

TEST(DeadzoneGrowthFault, SurfaceWithoutADeadZoneGainsOne) {
  FaultSpec f = spec(FaultType::kDeadzoneGrowth);
  f.growth_rad = 0.04;
  Pair p(kLeftElevon, none_preset(), f);
  for (const auto& s : p.run(200, slow_sine)) {
    if (s.t < kOnset) {
      ASSERT_EQ(s.faulty, s.healthy);
    } else {
      ASSERT_DOUBLE_EQ(s.faulty, dead_zone(s.rep.command_rad, 1.0, 0.04, 0.04)) << "t = " << s.t;
    }
  }
}

TEST(BacklashGrowthFault, GapWidenedOnBothSides) {
  const double g = 0.02;
  const ActuatorPreset bl = backlash_preset();
  FaultSpec f = spec(FaultType::kBacklashGrowth);
  f.growth_rad = g;
  Pair p(kLeftElevon, bl, f);
  // Reference: the play operator with the widened gap from the onset, starting from the output there.
  const auto steps = p.run(400, slow_sine);
  Backlash ref(bl.slope, bl.backlash_right_rad + g, bl.backlash_left_rad - g, steps[kOnsetStep - 1].healthy);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (steps[k].t < kOnset) {
      ASSERT_EQ(steps[k].faulty, steps[k].healthy);
    } else {
      ASSERT_DOUBLE_EQ(steps[k].faulty, ref.step(steps[k].rep.command_rad)) << "t = " << steps[k].t;
    }
  }
  // The wider gap holds the output longer on a reversal: the outputs differ.
  double max_diff = 0.0;
  for (const auto& s : steps) max_diff = std::max(max_diff, std::abs(s.faulty - s.healthy));
  EXPECT_GT(max_diff, 0.5 * bl.slope * g);
}

// ------------------------------------------------------------------------ oscillation

TEST(OscillationFault, LiquidAddsTheSinusoid) {
  FaultSpec f = spec(FaultType::kOscillation);
  f.oscillation = OscillationMode::kLiquid;
  f.amplitude_rad = 2.0 * kRadPerDeg;
  f.frequency_hz = 3.0;
  Pair p(kLeftElevon, dead_zone_preset(), f);
  for (const auto& s : p.run(300, slow_sine)) {
    if (s.t < kOnset) {
      ASSERT_EQ(s.faulty, s.healthy);
    } else {
      const double osc = f.amplitude_rad * std::sin(2.0 * kPi * f.frequency_hz * (s.t - kOnset));
      ASSERT_NEAR(s.faulty, s.healthy + osc, 1e-15) << "t = " << s.t;
    }
  }
}

TEST(OscillationFault, SolidReplacesTheOutput) {
  FaultSpec f = spec(FaultType::kOscillation);
  f.oscillation = OscillationMode::kSolid;
  f.amplitude_rad = 5.0 * kRadPerDeg;
  f.frequency_hz = 0.75;
  Pair p(kPitchFlap, none_preset(), f);
  double peak = 0.0;
  for (const auto& s : p.run(kOnsetStep + 400, slow_sine)) {
    if (s.t < kOnset) {
      ASSERT_EQ(s.faulty, s.healthy);
    } else {
      ASSERT_NEAR(s.faulty, f.amplitude_rad * std::sin(2.0 * kPi * f.frequency_hz * (s.t - kOnset)), 1e-15);
      peak = std::max(peak, std::abs(s.faulty));
    }
  }
  // Amplitude exact: the sampled peak is within one step's change of the amplitude.
  EXPECT_LE(peak, f.amplitude_rad);
  EXPECT_GT(peak, f.amplitude_rad * std::cos(2.0 * kPi * f.frequency_hz * kExactDt));
}

TEST(OscillationFault, FrequencyExact) {
  // Zero crossings of the solid oscillation every 1 / (2 f) seconds after onset.
  FaultSpec f = spec(FaultType::kOscillation);
  f.oscillation = OscillationMode::kSolid;
  f.amplitude_rad = 0.1;
  f.frequency_hz = 2.0;  // half period 0.25 s = 32 steps of 1/128 s
  Pair p(kLeftElevon, none_preset(), f);
  const auto steps = p.run(kOnsetStep + 129, [](double) { return 0.0; });
  for (int n = 0; n <= 4; ++n) EXPECT_NEAR(steps[kOnsetStep + 32 * n].faulty, 0.0, 1e-15) << n;
  EXPECT_NEAR(steps[kOnsetStep + 16].faulty, 0.1, 1e-15);   // quarter period: +A
  EXPECT_NEAR(steps[kOnsetStep + 48].faulty, -0.1, 1e-15);  // three quarters: -A
}

// ------------------------------------------------------------------------ onset, duration, clear

TEST(FaultTiming, OnsetExactlyAtTheActivationTime) {
  // Activation at an arbitrary sample time t_k (not a power of two): the step at t_k is faulty, t_{k-1} is not.
  const double dt = 0.001;
  const std::int64_t k0 = 8000;
  FaultSpec f = spec(FaultType::kFloat, step_time(k0, dt));  // as the loop computes t_k
  ActuatorChannel ch(limits_of(kLeftElevon), none_preset());
  ch.set_fault_stage(std::make_unique<SurfaceFault>(f, limits_of(kLeftElevon)));
  for (std::int64_t k = k0 - 3; k < k0 + 3; ++k) {
    const double out = ch.step(0.1, step_time(k, dt), dt).output_rad;
    if (k < k0) {
      EXPECT_NE(out, 0.0) << "k = " << k;
    } else {
      EXPECT_EQ(out, 0.0) << "k = " << k;
    }
  }
  const SurfaceFault sf(f, limits_of(kLeftElevon));
  EXPECT_FALSE(sf.active_at(std::nextafter(f.activation_s, 0.0)));
  EXPECT_TRUE(sf.active_at(f.activation_s));
}

TEST(FaultTiming, DurationEndsItAndTheHealthyChainResumes) {
  for (FaultType type :
       {FaultType::kStuck, FaultType::kFloat, FaultType::kHardover, FaultType::kBias, FaultType::kLossOfEffectiveness,
        FaultType::kOscillation, FaultType::kRateDegradation, FaultType::kDeadzoneGrowth}) {
    FaultSpec f = spec(type, kOnset, 0.25);  // active on [0.5, 0.75)
    f.factor = 0.5;
    f.bias_rad = 0.05;
    f.amplitude_rad = 0.05;
    f.frequency_hz = 1.5;
    f.growth_rad = 0.2;
    Pair p(kLeftElevon, none_preset(), f);
    // Fast enough (1.8 rad/s) for the halved rate limit to bite, slow enough for the healthy one (2.6 rad/s).
    const auto steps = p.run(256, [](double t) { return 0.3 * std::sin(6.0 * t); });
    bool differed = false;
    for (const auto& s : steps) {
      if (s.t < kOnset) {
        ASSERT_EQ(s.faulty, s.healthy) << fault_type_name(type) << " t = " << s.t;
      }
      if (s.t >= kOnset && s.t < 0.75) differed = differed || s.faulty != s.healthy;
    }
    EXPECT_TRUE(differed) << fault_type_name(type) << " had no effect while active";
    const SurfaceFault sf(f, limits_of(kLeftElevon));
    EXPECT_TRUE(sf.active_at(0.75 - kExactDt));
    EXPECT_FALSE(sf.active_at(0.75));
    // Once it has ended the surface follows its commands again (within the rate limit: a hard-over
    // surface slews back), and well before the end of the run it is exactly healthy.
    EXPECT_EQ(steps.back().faulty, steps.back().healthy) << fault_type_name(type);
  }
}

TEST(FaultTiming, ClearRestoresTheHealthyChain) {
  ActuatorChannel healthy(limits_of(kLeftElevon), dead_zone_preset());
  ActuatorChannel faulty(limits_of(kLeftElevon), dead_zone_preset());
  faulty.set_fault_stage(std::make_unique<SurfaceFault>(spec(FaultType::kFloat, 0.0), limits_of(kLeftElevon)));
  for (std::int64_t k = 0; k < 300; ++k) {
    const double t = t_of(k), u = slow_sine(t);
    if (k == 100) faulty.clear_fault();
    const double h = healthy.step(u, t, kExactDt).output_rad, f = faulty.step(u, t, kExactDt).output_rad;
    if (k < 100) {
      ASSERT_EQ(f, 0.0);
    } else {
      ASSERT_EQ(f, h) << "k = " << k;  // the rate limiter kept following u, so nothing lags behind
    }
  }
  EXPECT_EQ(faulty.fault_stage(), nullptr);
}

// ------------------------------------------------------------------------ ActuatorStage + health

ActuatorStage paper_stage(const ActuatorPreset& preset = none_preset()) {
  return ActuatorStage(ActuatorBank(paper_limits(), preset));
}

// Start at 0 (no rate limiting from rest), stay positive (AMTs) and slow.
SurfaceVector slow_commands(double t) {
  SurfaceVector u;
  for (int i = 0; i < kSurfaces; ++i) u[i] = (0.02 + 0.01 * i) * (1.0 - std::cos(t));
  return u;
}

TEST(ActuatorStageFaults, InstalledAtActivationAndReportedOnHealth) {
  ActuatorStage stage = paper_stage();
  FaultSpec f = spec(FaultType::kLossOfEffectiveness);
  f.factor = 0.4;
  f.id = "cli:42";
  stage.schedule_fault(kPitchFlap, f);
  EXPECT_EQ(installed_fault(stage.bank(), kPitchFlap), nullptr);  // queued, not yet installed
  for (std::int64_t k = 0; k < kOnsetStep + 10; ++k) {
    const double t = t_of(k);
    const SurfaceVector g = stage.step(slow_commands(t), t, kExactDt);
    const SurfaceHealth h = stage.health(kPitchFlap, t);
    if (k < kOnsetStep) {
      EXPECT_FALSE(h.fault_active) << k;
      EXPECT_FALSE(h.type.has_value());
      EXPECT_EQ(h.effectiveness, 1.0);
      EXPECT_EQ(g[kPitchFlap], slow_commands(t)[kPitchFlap]);
    } else {
      ASSERT_TRUE(h.fault_active) << k;
      EXPECT_EQ(h.type, FaultType::kLossOfEffectiveness);
      EXPECT_EQ(h.fault_id, "cli:42");
      EXPECT_EQ(h.effectiveness, 0.4);
      EXPECT_FALSE(h.position_fixed);
      EXPECT_EQ(g[kPitchFlap], 0.4 * slow_commands(t)[kPitchFlap]);
    }
    // The other surfaces are untouched.
    EXPECT_FALSE(stage.health(kLeftElevon, t).fault_active);
    EXPECT_EQ(g[kLeftElevon], slow_commands(t)[kLeftElevon]);
  }
}

TEST(ActuatorStageFaults, HealthOfEachType) {
  struct Case {
    FaultType type;
    double effectiveness;
    bool fixed;
  };
  const Case cases[] = {{FaultType::kStuck, 1.0, true},           {FaultType::kHardover, 1.0, true},
                        {FaultType::kFloat, 0.0, false},          {FaultType::kLossOfEffectiveness, 0.25, false},
                        {FaultType::kBias, 1.0, false},           {FaultType::kRateDegradation, 1.0, false},
                        {FaultType::kDeadzoneGrowth, 1.0, false}, {FaultType::kBacklashGrowth, 1.0, false},
                        {FaultType::kOscillation, 1.0, false}};
  for (const Case& c : cases) {
    ActuatorStage stage = paper_stage();
    FaultSpec f = spec(c.type);
    f.factor = 0.25;
    f.bias_rad = 0.01;
    f.growth_rad = 0.01;
    f.amplitude_rad = 0.01;
    f.frequency_hz = 1.0;
    f.hardover = HardoverDirection::kUpper;
    stage.schedule_fault(kLeftElevon, f);
    double before_onset = 0.0;
    for (std::int64_t k = 0; k < kOnsetStep + 3; ++k) {
      const SurfaceVector g = stage.step(slow_commands(t_of(k)), t_of(k), kExactDt);
      if (k == kOnsetStep - 1) before_onset = g[kLeftElevon];
    }
    const double t = t_of(kOnsetStep + 2);
    const SurfaceHealth h = stage.health(kLeftElevon, t);
    SCOPED_TRACE(fault_type_name(c.type));
    EXPECT_TRUE(h.fault_active);
    EXPECT_EQ(h.type, c.type);
    EXPECT_EQ(h.fault_id, f.id);
    EXPECT_EQ(h.effectiveness, c.effectiveness);
    EXPECT_EQ(h.position_fixed, c.fixed);
    if (c.type == FaultType::kStuck) {
      EXPECT_EQ(h.fixed_position_rad, before_onset);
    }
    if (c.type == FaultType::kHardover) {
      // Reported where the surface is now (slewing towards the upper limit), as the allocator needs it.
      EXPECT_EQ(h.fixed_position_rad, stage.bank().channel(kLeftElevon).output());
      EXPECT_GT(h.fixed_position_rad, before_onset);
    }
  }
}

TEST(ActuatorStageFaults, HardoverHealthEndsAtTheLimit) {
  ActuatorStage stage = paper_stage();
  FaultSpec f = spec(FaultType::kHardover);  // latched: the command is positive at onset
  stage.schedule_fault(kRightAmt, f);
  for (std::int64_t k = 0; k < kOnsetStep + 128; ++k) stage.step(slow_commands(t_of(k)), t_of(k), kExactDt);
  const SurfaceHealth h = stage.health(kRightAmt, t_of(kOnsetStep + 127));
  EXPECT_TRUE(h.position_fixed);
  EXPECT_EQ(h.fixed_position_rad, limits_of(kRightAmt).position_max_rad);
}

TEST(ActuatorStageFaults, DurationEndReportsHealthy) {
  ActuatorStage stage = paper_stage();
  stage.schedule_fault(kLeftElevon, spec(FaultType::kFloat, kOnset, 0.25));
  for (std::int64_t k = 0; k < 128; ++k) stage.step(slow_commands(t_of(k)), t_of(k), kExactDt);
  EXPECT_TRUE(stage.health(kLeftElevon, 0.75 - kExactDt).fault_active);
  const SurfaceHealth h = stage.health(kLeftElevon, 0.75);
  EXPECT_FALSE(h.fault_active);
  EXPECT_EQ(h.effectiveness, 1.0);
  EXPECT_FALSE(h.position_fixed);
}

TEST(ActuatorStageFaults, ClearRemovesInstalledAndQueued) {
  ActuatorStage stage = paper_stage();
  stage.schedule_fault(kLeftElevon, spec(FaultType::kFloat, 0.0));
  stage.schedule_fault(kLeftElevon, spec(FaultType::kStuck, 1.0));  // queued for later
  stage.step(slow_commands(0.0), 0.0, kExactDt);
  EXPECT_TRUE(stage.health(kLeftElevon, 0.0).fault_active);
  stage.clear_faults(kLeftElevon);
  EXPECT_FALSE(stage.health(kLeftElevon, 0.0).fault_active);
  ActuatorStage healthy = paper_stage();
  healthy.step(slow_commands(0.0), 0.0, kExactDt);
  for (std::int64_t k = 1; k < 256; ++k) {  // past 1.0 s: the queued stuck must not appear
    const SurfaceVector a = stage.step(slow_commands(t_of(k)), t_of(k), kExactDt);
    const SurfaceVector b = healthy.step(slow_commands(t_of(k)), t_of(k), kExactDt);
    ASSERT_EQ(a, b) << "k = " << k;
  }
  EXPECT_EQ(installed_fault(stage.bank(), kLeftElevon), nullptr);
}

TEST(ActuatorStageFaults, LaterFaultReplacesEarlier) {
  ActuatorStage stage = paper_stage();
  stage.schedule_fault(kLeftElevon, spec(FaultType::kFloat, 0.25));
  FaultSpec loe = spec(FaultType::kLossOfEffectiveness, 0.5);
  loe.factor = 0.5;
  stage.schedule_fault(kLeftElevon, loe);
  for (std::int64_t k = 0; k < 96; ++k) {
    const double t = t_of(k);
    const SurfaceVector g = stage.step(slow_commands(t), t, kExactDt);
    const double u = slow_commands(t)[kLeftElevon];
    if (t < 0.25) {
      ASSERT_EQ(g[kLeftElevon], u);
    } else if (t < 0.5) {
      ASSERT_EQ(g[kLeftElevon], 0.0);
    } else {
      ASSERT_EQ(g[kLeftElevon], 0.5 * u);
    }
  }
  EXPECT_EQ(stage.health(kLeftElevon, t_of(95)).type, FaultType::kLossOfEffectiveness);
}

// ------------------------------------------------------------------------ refusal of bad parameters

std::string expect_refused(const FaultSpec& f, const SurfaceLimits& l, const std::string& reason_part) {
  const std::string why = validate_fault(f, l);
  EXPECT_NE(why, "") << "accepted: " << fault_type_name(f.type);
  EXPECT_NE(why.find(reason_part), std::string::npos) << "reason '" << why << "' lacks '" << reason_part << "'";
  // The fault model and the stage refuse it with the same reason.
  try {
    SurfaceFault sf(f, l);
    ADD_FAILURE() << "SurfaceFault accepted " << fault_type_name(f.type);
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), why);
  }
  return why;
}

TEST(FaultValidation, RefusesBadParametersWithTheReason) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const SurfaceLimits elevon = limits_of(kLeftElevon), amt = limits_of(kRightAmt);

  FaultSpec f = spec(FaultType::kLossOfEffectiveness);
  for (double k : {nan, -0.1, 1.5, inf}) {
    f.factor = k;
    expect_refused(f, elevon, "factor must be in [0, 1]");
  }
  f = spec(FaultType::kRateDegradation);
  for (double k : {nan, 0.0, -0.5, 1.01}) {
    f.factor = k;
    expect_refused(f, elevon, "rate_degradation factor must be in (0, 1]");
  }
  f = spec(FaultType::kStuck);
  f.angle_rad = 31.0 * kRadPerDeg;
  expect_refused(f, elevon, "outside the surface's limits");
  f.angle_rad = -1.0 * kRadPerDeg;  // AMTs only deflect in [0, 60] deg
  const std::string amt_why = expect_refused(f, amt, "outside the surface's limits");
  EXPECT_NE(amt_why.find("60"), std::string::npos) << amt_why;  // names the limits
  f.angle_rad = nan;
  expect_refused(f, elevon, "not a finite number");

  f = spec(FaultType::kFloat, kOnset, -1.0);
  expect_refused(f, elevon, "duration must be a finite time >= 0");
  f = spec(FaultType::kFloat, kOnset, nan);
  expect_refused(f, elevon, "duration must be a finite time >= 0");
  f = spec(FaultType::kFloat, -0.5);
  expect_refused(f, elevon, "activation time must be a finite time >= 0");
  f = spec(FaultType::kFloat, nan);
  expect_refused(f, elevon, "activation time");

  f = spec(FaultType::kOscillation);
  f.amplitude_rad = 0.01;
  f.frequency_hz = 0.0;
  expect_refused(f, elevon, "frequency must be > 0 Hz");
  f.frequency_hz = -2.0;
  expect_refused(f, elevon, "frequency must be > 0 Hz");
  f.frequency_hz = nan;
  expect_refused(f, elevon, "frequency must be > 0 Hz");
  f.frequency_hz = 1.0;
  f.amplitude_rad = nan;
  expect_refused(f, elevon, "amplitude");
  f.amplitude_rad = -0.01;
  expect_refused(f, elevon, "amplitude");

  f = spec(FaultType::kBias);
  f.bias_rad = nan;
  expect_refused(f, elevon, "bias is not a finite number");
  f.bias_rad = 2.0;  // more than the 60 deg travel
  expect_refused(f, elevon, "larger than the surface's travel");

  f = spec(FaultType::kDeadzoneGrowth);
  f.growth_rad = -0.01;
  expect_refused(f, elevon, "growth must be a width");
  f = spec(FaultType::kBacklashGrowth);
  f.growth_rad = nan;
  expect_refused(f, elevon, "growth must be a width");
}

TEST(FaultValidation, AcceptsGoodParameters) {
  const SurfaceLimits elevon = limits_of(kLeftElevon);
  FaultSpec f = spec(FaultType::kLossOfEffectiveness);
  for (double k : {0.0, 0.5, 1.0}) {
    f.factor = k;
    EXPECT_EQ(validate_fault(f, elevon), "") << k;
  }
  f = spec(FaultType::kStuck);
  f.angle_rad = 30.0 * kRadPerDeg;
  EXPECT_EQ(validate_fault(f, elevon), "");
  f = spec(FaultType::kOscillation);
  f.amplitude_rad = 0.02;
  f.frequency_hz = 5.0;
  EXPECT_EQ(validate_fault(f, elevon), "");
  EXPECT_EQ(validate_fault(spec(FaultType::kHardover, 0.0, 3.0), elevon), "");
}

TEST(FaultValidation, ScheduleFaultRefusesWithTheReasonAndQueuesNothing) {
  ActuatorStage stage = paper_stage();
  FaultSpec f = spec(FaultType::kStuck, 0.0);
  f.angle_rad = 70.0 * kRadPerDeg;
  try {
    stage.schedule_fault(kRightAmt, f);
    FAIL() << "schedule_fault accepted a stuck angle outside the AMT's limits";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), validate_fault(f, limits_of(kRightAmt)));
  }
  FaultSpec g = spec(FaultType::kFloat, 0.0);
  for (int bad : {-1, kSurfaces, 99}) {
    try {
      stage.schedule_fault(bad, g);
      ADD_FAILURE() << "accepted surface " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("no surface with index " + std::to_string(bad)), std::string::npos)
          << e.what();
    }
  }
  stage.step(slow_commands(0.0), 0.0, kExactDt);
  for (int i = 0; i < kSurfaces; ++i) EXPECT_FALSE(stage.health(i, 0.0).fault_active) << i;
  EXPECT_THROW(inject_fault(stage.bank(), kRightAmt, f), std::invalid_argument);
}

// ------------------------------------------------------------------------ scenario loader

// A temp copy of config/ so scenario files can be written next to the real presets
// (the loader resolves presets at <scenario dir>/../<kind>/<name>.yaml).
class ScenarioFaults : public ::testing::Test {
 protected:
  ScenarioFaults() : tmp_("fault_loader") {
    fs::copy(test::config_dir(), tmp_.path() / "config", fs::copy_options::recursive);
  }
  std::string write(const std::string& name, const std::string& faults_yaml) {
    std::ifstream in(test::scenario_path("paper-deadzone"));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto pos = text.find("faults: []");
    EXPECT_NE(pos, std::string::npos) << "paper-deadzone.yaml no longer has 'faults: []'";
    text.replace(pos, std::string("faults: []").size(), faults_yaml);
    const fs::path p = tmp_.path() / "config" / "scenarios" / (name + ".yaml");
    std::ofstream(p) << text;
    return p.string();
  }
  // Loads and expects a ConfigError naming the file and the key (and optionally more text).
  void expect_error(const std::string& name, const std::string& faults_yaml, const std::string& key,
                    const std::string& more = "") {
    const std::string path = write(name, faults_yaml);
    try {
      config::load_scenario(path);
      ADD_FAILURE() << name << ": loaded without error";
    } catch (const config::ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << name << ": message does not name the file: " << msg;
      EXPECT_NE(msg.find("'" + key), std::string::npos) << name << ": message does not name key " << key << ": " << msg;
      if (!more.empty()) {
        EXPECT_NE(msg.find(more), std::string::npos) << name << ": lacks '" << more << "': " << msg;
      }
    }
  }
  test::TempDir tmp_;
};

TEST_F(ScenarioFaults, LoadsEveryTypeWithItsParameters) {
  const std::string path = write("all-types",
                                 "faults:\n"
                                 "  - {surface: left_elevon, type: stuck, at_s: 8.0, angle_deg: -5, id: a}\n"
                                 "  - {surface: right_elevon, type: hardover, at_s: 8.5, direction: upper}\n"
                                 "  - {surface: pitch_flap, type: float, at_s: 9.0, duration_s: 2.0}\n"
                                 "  - {surface: left_amt, type: loss_of_effectiveness, at_s: 1, factor: 0.5}\n"
                                 "  - {surface: right_amt, type: bias, at_s: 1, bias_deg: 2}\n"
                                 "  - {surface: left_elevon, type: rate_degradation, at_s: 12, factor: 0.25}\n"
                                 "  - {surface: left_elevon, type: deadzone_growth, at_s: 13, growth_deg: 1}\n"
                                 "  - {surface: left_elevon, type: backlash_growth, at_s: 14, growth_deg: 0.5}\n"
                                 "  - {surface: pitch_flap, type: oscillation, at_s: 15, amplitude_deg: 3,"
                                 " frequency_hz: 2.5, mode: solid}\n");
  const Scenario s = config::load_scenario(path);
  ASSERT_EQ(s.faults.size(), 9u);
  EXPECT_EQ(s.faults[0].surface, 0);
  EXPECT_EQ(s.faults[0].spec.type, FaultType::kStuck);
  ASSERT_TRUE(s.faults[0].spec.angle_rad.has_value());
  EXPECT_DOUBLE_EQ(*s.faults[0].spec.angle_rad, -5 * kRadPerDeg);
  EXPECT_EQ(s.faults[0].spec.id, "a");
  EXPECT_EQ(s.faults[0].spec.activation_s, 8.0);
  EXPECT_EQ(s.faults[1].spec.hardover, HardoverDirection::kUpper);
  EXPECT_NE(s.faults[1].spec.id.find("faults[1]"), std::string::npos);  // default id names the entry
  EXPECT_EQ(s.faults[2].spec.duration_s, 2.0);
  EXPECT_EQ(s.faults[3].spec.factor, 0.5);
  EXPECT_DOUBLE_EQ(s.faults[4].spec.bias_rad, 2 * kRadPerDeg);
  EXPECT_EQ(s.faults[5].spec.factor, 0.25);
  EXPECT_DOUBLE_EQ(s.faults[6].spec.growth_rad, 1 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(s.faults[7].spec.growth_rad, 0.5 * kRadPerDeg);
  EXPECT_EQ(s.faults[8].spec.oscillation, OscillationMode::kSolid);
  EXPECT_DOUBLE_EQ(s.faults[8].spec.amplitude_rad, 3 * kRadPerDeg);
  EXPECT_EQ(s.faults[8].spec.frequency_hz, 2.5);
  // A stuck fault without angle_deg freezes at the onset value.
  const Scenario t =
      config::load_scenario(write("stuck-onset", "faults: [{surface: pitch_flap, type: stuck, at_s: 8}]"));
  EXPECT_FALSE(t.faults.at(0).spec.angle_rad.has_value());
  EXPECT_EQ(t.faults.at(0).spec.hardover, HardoverDirection::kLatched);
}

TEST_F(ScenarioFaults, RefusesUnknownSurface) {
  expect_error("bad-surface", "faults: [{surface: rudder, type: float, at_s: 8}]", "faults[0].surface", "rudder");
}

TEST_F(ScenarioFaults, RefusesUnknownType) {
  expect_error("bad-type", "faults: [{surface: left_elevon, type: jammed, at_s: 8}]", "faults[0].type", "jammed");
}

TEST_F(ScenarioFaults, RefusesMissingParameters) {
  expect_error("no-factor", "faults: [{surface: left_elevon, type: loss_of_effectiveness, at_s: 8}]",
               "faults[0].factor", "missing");
  expect_error("no-frequency",
               "faults: [{surface: left_elevon, type: oscillation, at_s: 8, amplitude_deg: 1, mode: liquid}]",
               "faults[0].frequency_hz", "missing");
  expect_error("no-bias", "faults: [{surface: left_elevon, type: bias, at_s: 8}]", "faults[0].bias_deg", "missing");
  expect_error("no-at", "faults: [{surface: left_elevon, type: float}]", "faults[0].at_s", "missing");
  expect_error("no-surface", "faults: [{type: float, at_s: 8}]", "faults[0].surface", "missing");
  // The second entry is the bad one: the key names its index.
  expect_error("second",
               "faults: [{surface: left_elevon, type: float, at_s: 8}, {surface: right_amt, type: bias, at_s: 8}]",
               "faults[1].bias_deg", "missing");
}

TEST_F(ScenarioFaults, RefusesOutOfRangeValuesWithTheReason) {
  expect_error("factor-high", "faults: [{surface: left_elevon, type: loss_of_effectiveness, at_s: 8, factor: 1.5}]",
               "faults[0]", "factor must be in [0, 1]");
  expect_error("angle-out", "faults: [{surface: right_amt, type: stuck, at_s: 8, angle_deg: -10}]", "faults[0]",
               "outside the surface's limits");
  expect_error("angle-out-surface", "faults: [{surface: right_amt, type: stuck, at_s: 8, angle_deg: -10}]", "faults[0]",
               "right_amt");
  expect_error("neg-duration", "faults: [{surface: left_elevon, type: float, at_s: 8, duration_s: -1}]",
               "faults[0].duration_s", ">= 0");
  expect_error("zero-freq",
               "faults: [{surface: left_elevon, type: oscillation, at_s: 8, amplitude_deg: 1, frequency_hz: 0,"
               " mode: liquid}]",
               "faults[0].frequency_hz", "> 0");
  expect_error("nan-factor", "faults: [{surface: left_elevon, type: loss_of_effectiveness, at_s: 8, factor: .nan}]",
               "faults[0].factor", "finite");
  expect_error("bad-direction", "faults: [{surface: left_elevon, type: hardover, at_s: 8, direction: up}]",
               "faults[0].direction", "latched");
}

TEST_F(ScenarioFaults, RefusesKeysThatDoNotBelongToTheType) {
  // A typo or another type's parameter would otherwise be silently ignored.
  expect_error("typo", "faults: [{surface: left_elevon, type: loss_of_effectiveness, at_s: 8, factr: 0.5}]",
               "faults[0].factr", "not known");
  expect_error("foreign", "faults: [{surface: left_elevon, type: float, at_s: 8, angle_deg: 3}]", "faults[0].angle_deg",
               "not known");
}

TEST_F(ScenarioFaults, RefusesAFaultsKeyThatIsNotAList) {
  expect_error("not-list", "faults: {surface: left_elevon}", "faults", "list");
}

// A scenario named by a bare file name (`cd config/scenarios && fcs-sim --scenario x.yaml`) finds its
// presets in ../aircraft etc. like any other path, although fs::path("x.yaml").parent_path() is "".
TEST_F(ScenarioFaults, BareFileNameResolvesPresetsNextToItsDirectory) {
  write("bare-name", "faults: [{surface: left_elevon, type: float, at_s: 8}]");
  struct Cwd {
    fs::path saved = fs::current_path();
    ~Cwd() { fs::current_path(saved); }
  } restore;
  fs::current_path(tmp_.path() / "config" / "scenarios");
  try {
    const Scenario s = config::load_scenario("bare-name.yaml");
    EXPECT_EQ(s.faults.size(), 1u);
  } catch (const config::ConfigError& e) {
    ADD_FAILURE() << e.what();
  }
}

}  // namespace
}  // namespace fcs
