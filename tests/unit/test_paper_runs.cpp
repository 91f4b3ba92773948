// End to end: the paper's 20 s runs (A10) in process, from the shipped scenarios, checked against
// the paper's claims (adaptive beats baseline; the pure sign form chatters) and the surface limits.
#include "fcs/actuator.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/loop/closed_loop.hpp"
#include "fcs/metrics.hpp"
#include "fcs/trace.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

namespace fcs {
namespace {

struct PaperRunResult {
  Scenario scenario;
  RunMetrics metrics;
};

// Runs a scenario and, at every step, checks the surfaces against their limits:
//   - gamma inside [lo, hi];
//   - the rate-limited command (SPEC §4 step 2) of an independent actuator bank fed with the loop's
//     u moves by at most rho dt per step, and that bank's gamma is the loop's gamma;
//   - hence gamma itself moves by at most phi rho dt per step (the nonlinearity is phi-Lipschitz).
PaperRunResult run(const std::string& name) {
  PaperRunResult out;
  out.scenario = config::load_scenario(test::scenario_path(name));
  const Scenario& s = out.scenario;
  ClosedLoop loop(s, test::shipped_settings());
  MetricsAccumulator acc(s.aircraft.effectiveness(), s.aircraft.limits);
  ActuatorBank shadow(s.aircraft.limits, s.actuator);
  const double dt = s.step_s;
  const double phi = s.actuator.slope;
  SurfaceVector prev_cmd = SurfaceVector::Zero(), prev_gamma = SurfaceVector::Zero();
  TraceRow row;
  std::int64_t k = 0;
  int reported = 0;
  while (!loop.done()) {
    loop.step(row);
    acc.add(row);
    EXPECT_EQ(row.step, k);
    std::array<ActuatorStepReport, kSurfaces> rep{};
    const SurfaceVector g = shadow.step(row.u, row.t_s, dt, &rep);
    for (int i = 0; i < kSurfaces && reported < 20; ++i) {
      const auto& L = s.aircraft.limits[static_cast<std::size_t>(i)];
      const double cmd = rep[static_cast<std::size_t>(i)].command_rad;
      const double rate_step = L.rate_limit_rad_s * dt;
      const bool ok = row.gamma[i] >= L.position_min_rad && row.gamma[i] <= L.position_max_rad &&
                      std::abs(cmd - prev_cmd[i]) <= rate_step * (1 + 1e-12) &&
                      std::abs(g[i] - row.gamma[i]) <= 1e-12 &&
                      std::abs(row.gamma[i] - prev_gamma[i]) <= phi * rate_step * (1 + 1e-9) + 1e-15;
      if (!ok) {
        ++reported;
        ADD_FAILURE() << name << " step " << k << " surface " << kSurfaceNames[static_cast<std::size_t>(i)]
                      << ": gamma " << row.gamma[i] << " in [" << L.position_min_rad << ", " << L.position_max_rad
                      << "], gamma step " << row.gamma[i] - prev_gamma[i] << " (max " << phi * rate_step
                      << "), command step " << cmd - prev_cmd[i] << " (max " << rate_step << "), shadow gamma " << g[i];
      }
      prev_cmd[i] = cmd;
      prev_gamma[i] = row.gamma[i];
    }
    ++k;
  }
  out.metrics = acc.result();
  EXPECT_EQ(out.metrics.steps, s.steps());
  EXPECT_EQ(out.metrics.steps, 20000);
  EXPECT_TRUE(out.metrics.bounded) << name;
  return out;
}

double total_variation(const RunMetrics& m) {
  return std::accumulate(m.total_variation_deg.begin(), m.total_variation_deg.end(), 0.0);
}

class PaperRun : public ::testing::TestWithParam<const char*> {};

TEST_P(PaperRun, AdaptiveHasLowerRmsThanBaseline) {
  const std::string preset = GetParam();
  const PaperRunResult adaptive = run("paper-" + preset);
  const PaperRunResult baseline = run("paper-" + preset + "-baseline");
  ASSERT_EQ(adaptive.scenario.controller.kind, ControllerKind::kAdaptiveNn);
  ASSERT_EQ(baseline.scenario.controller.kind, ControllerKind::kBaseline);
  const RunMetrics& a = adaptive.metrics;
  const RunMetrics& b = baseline.metrics;
  EXPECT_LT(a.rms_alpha_deg, b.rms_alpha_deg) << preset;
  EXPECT_LT(a.rms_beta_deg, b.rms_beta_deg) << preset;
  EXPECT_LT(a.rms_p_deg_s, b.rms_p_deg_s) << preset;
  std::printf("%s: rms alpha %.4f vs %.4f deg, beta %.4f vs %.4f deg, p %.4f vs %.4f deg/s (adaptive vs baseline)\n",
              preset.c_str(), a.rms_alpha_deg, b.rms_alpha_deg, a.rms_beta_deg, b.rms_beta_deg, a.rms_p_deg_s,
              b.rms_p_deg_s);
}

TEST_P(PaperRun, SignFormChattersAtLeastFiveTimesMore) {
  const std::string preset = GetParam();
  const PaperRunResult sat = run("paper-" + preset);
  const PaperRunResult sign = run("paper-" + preset + "-sign");
  ASSERT_EQ(sat.scenario.controller.adaptive.robust_term, RobustTerm::kSaturation);
  ASSERT_EQ(sign.scenario.controller.adaptive.robust_term, RobustTerm::kSign);
  const double tv_sat = total_variation(sat.metrics), tv_sign = total_variation(sign.metrics);
  EXPECT_GT(tv_sat, 0.0);
  EXPECT_GE(tv_sign, 5.0 * tv_sat) << preset << ": sign " << tv_sign << " deg, saturation " << tv_sat << " deg";
  std::printf("%s: total variation sign %.1f deg, saturation %.1f deg (x%.1f)\n", preset.c_str(), tv_sign, tv_sat,
              tv_sign / tv_sat);
}

INSTANTIATE_TEST_SUITE_P(Presets, PaperRun, ::testing::Values("deadzone", "backlash"));

class PaperLimits : public ::testing::TestWithParam<const char*> {};

TEST_P(PaperLimits, EverySurfaceInsideItsLimitsAtEveryStep) {
  // run() does the per-step checks; here only the runs that no other test covers.
  run(GetParam());
}

INSTANTIATE_TEST_SUITE_P(Scenarios, PaperLimits,
                         ::testing::Values("paper-none", "paper-none-sign", "paper-none-baseline"),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           std::string n = p.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST(PaperRunDeterminism, SameScenarioSameNumbers) {
  // SPEC §8 relies on it: two runs of the same scenario agree to the last bit.
  const Scenario s = config::load_scenario(test::scenario_path("paper-backlash"));
  ClosedLoop a(s, test::shipped_settings()), b(s, test::shipped_settings());
  TraceRow ra, rb;
  for (int k = 0; k < 3000; ++k) {
    a.step(ra);
    b.step(rb);
    ASSERT_EQ(ra.x, rb.x) << "k = " << k;
    ASSERT_EQ(ra.u, rb.u) << "k = " << k;
    ASSERT_EQ(ra.gamma, rb.gamma) << "k = " << k;
  }
}

}  // namespace
}  // namespace fcs
