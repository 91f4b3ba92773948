// FDIR in the closed loop (fcs-sim's ClosedLoop, the code the services run): no false alarm and no
// change to the trace on the nominal paper runs, every fault of the bank on every surface detected on
// that surface, and the allocator flying around what was detected (reconfiguration: detected).
#include "fcs/config/loader.hpp"
#include "fcs/loop/fly.hpp"
#include "fcs/metrics.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace fcs::test {
namespace {

FdirConfig default_fdir() {
  FdirConfig f = config::load_fdir((config_dir() / "fdir" / "default.yaml").string());
  f.name = "default";
  return f;
}

struct LoopRun {
  std::vector<TraceRow> rows;
  std::vector<node::EventRecord> events;
  FdirMetrics fdir;
  RunMetrics metrics;
};

LoopRun fly(const Scenario& s) {
  LoopRun r;
  r.rows.reserve(static_cast<std::size_t>(s.steps()));
  const Flight f = fcs::fly(s, shipped_settings(),
                            [&](const TraceRow& row, const ControllerDiagnostics&) { r.rows.push_back(row); });
  r.events = f.events;
  r.metrics = f.metrics;
  if (f.metrics.fdir) r.fdir = *f.metrics.fdir;
  return r;
}

bool same_rows(const std::vector<TraceRow>& a, const std::vector<TraceRow>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].x != b[i].x || a[i].u != b[i].u || a[i].gamma != b[i].gamma || a[i].v != b[i].v) return false;
  }
  return true;
}

TEST(FdirRuns, NominalPaperRunsHaveNoFalseAlarmAndAnUnchangedTrace) {
  for (const char* name : {"paper-none", "paper-deadzone", "paper-backlash", "paper-none-baseline",
                           "paper-deadzone-baseline", "paper-backlash-baseline", "paper-deadzone-sign"}) {
    Scenario s = config::load_scenario(scenario_path(name));
    const LoopRun without = fly(s);
    s.fdir = default_fdir();
    const LoopRun with = fly(s);
    EXPECT_TRUE(with.events.empty()) << name << ": " << with.events.size()
                                     << " events, first: " << (with.events.empty() ? "" : with.events[0].text);
    EXPECT_TRUE(with.fdir.false_alarms.empty()) << name;
    EXPECT_TRUE(same_rows(without.rows, with.rows)) << name << ": the FDIR changed the loop";
  }
}

Scenario with_fault(const std::string& base, int surface, FaultSpec spec, Reconfiguration from) {
  Scenario s = config::load_scenario(scenario_path(base));
  s.fdir = default_fdir();
  s.allocator.reconfiguration = from;
  spec.activation_s = 8.0;
  spec.id = "test";
  s.faults = {ScheduledFault{surface, spec}};
  return s;
}

TEST(FdirRuns, EveryFaultOnEverySurfaceIsDetectedOnThatSurface) {
  std::vector<FaultSpec> specs(9);
  const FaultType types[] = {
      FaultType::kStuck,      FaultType::kHardover,        FaultType::kFloat,          FaultType::kLossOfEffectiveness,
      FaultType::kBias,       FaultType::kRateDegradation, FaultType::kDeadzoneGrowth, FaultType::kBacklashGrowth,
      FaultType::kOscillation};
  for (std::size_t i = 0; i < specs.size(); ++i) specs[i].type = types[i];
  specs[3].factor = 0.5;
  specs[4].bias_rad = 2.0 * kRadPerDeg;
  specs[5].factor = 0.2;
  specs[6].growth_rad = specs[7].growth_rad = 2.0 * kRadPerDeg;
  specs[8].amplitude_rad = 1.0 * kRadPerDeg;
  specs[8].frequency_hz = 2.0;
  for (const char* base : {"paper-deadzone", "paper-backlash"}) {
    for (const FaultSpec& f : specs) {
      for (int surface = 0; surface < kSurfaces; ++surface) {
        const LoopRun r = fly(with_fault(base, surface, f, Reconfiguration::kNone));
        const std::string what = std::string(base) + ": " + fault_type_name(f.type) + " on " +
                                 std::string(kSurfaceNames[static_cast<std::size_t>(surface)]);
        EXPECT_TRUE(r.fdir.missed.empty()) << what << " missed";
        EXPECT_TRUE(r.fdir.false_alarms.empty()) << what << ": false alarm on another surface";
        ASSERT_FALSE(r.fdir.detections.empty()) << what;
        EXPECT_EQ(r.fdir.detections[0].surface, surface) << what;
        EXPECT_GE(*r.fdir.detections[0].latency_ms, 9.0) << what << ": detected within the persistence";
      }
    }
  }
}

TEST(FdirRuns, TheAllocatorFliesAroundWhatWasDetected) {
  const Scenario detected = config::load_scenario(scenario_path("fault-stuck-left-elevon-wls-detected"));
  ASSERT_EQ(detected.allocator.reconfiguration, Reconfiguration::kDetected);
  Scenario truth = detected, none = detected;
  truth.allocator.reconfiguration = Reconfiguration::kTruth;
  none.allocator.reconfiguration = Reconfiguration::kNone;
  const LoopRun d = fly(detected), t = fly(truth), n = fly(none);
  ASSERT_EQ(d.fdir.detections.size(), 1u);
  const std::int64_t k = d.fdir.detections[0].detection_step;
  // Until the diagnosis reaches the allocator (step k+1), detected flies as none does; then it differs.
  for (std::size_t i = 0; i <= static_cast<std::size_t>(k); ++i) ASSERT_EQ(d.rows[i].u, n.rows[i].u) << "step " << i;
  EXPECT_NE(d.rows[static_cast<std::size_t>(k) + 1].u, n.rows[static_cast<std::size_t>(k) + 1].u);
  // And it tracks about as well as flying around the truth.
  EXPECT_LT(d.metrics.rms_alpha_deg, 1.1 * t.metrics.rms_alpha_deg);
  EXPECT_LT(d.metrics.rms_p_deg_s, 1.1 * t.metrics.rms_p_deg_s);
}

TEST(FdirRuns, TheResponseSwitchesTheAllocatorAtTheFirstDetection) {
  Scenario s = config::load_scenario(scenario_path("fault-stuck-left-elevon-wls-detected"));
  s.fdir = config::load_fdir((config_dir() / "fdir" / "wls-fault-tolerant-response.yaml").string());
  ASSERT_TRUE(s.fdir.response_allocator);
  const LoopRun r = fly(s);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].id, fcs::EventId::kFaultDetected);
  EXPECT_EQ(r.events[1].id, fcs::EventId::kAllocatorSwitched);
  EXPECT_EQ(r.events[1].step, r.events[0].step);
  EXPECT_NE(r.events[1].text.find("wls_fault_tolerant"), std::string::npos) << r.events[1].text;
}

}  // namespace
}  // namespace fcs::test
