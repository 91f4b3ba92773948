// FaultDetector / SurfaceMonitor: a surface's measured position against its healthy actuator model.
// The "measured" surface here is the bank's own chain (ActuatorChannel) with a fault installed, driven
// by a command that sweeps the surface's travel, so each test is the detector against the real fault
// model rather than against a hand-made signal.
#include "fcs/components.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/fault.hpp"
#include "fcs/fdir.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace fcs::test {
namespace {

constexpr double kDt = 0.001;

FdirDetection detection() { return config::load_fdir((config_dir() / "fdir" / "default.yaml").string()).detection; }

ActuatorPreset preset(const std::string& name) {
  return config::load_actuator_preset((config_dir() / "actuators" / (name + ".yaml")).string());
}

SurfaceLimits elevon() { return config::load_aircraft((config_dir() / "aircraft" / "ice101.yaml").string()).limits[0]; }

// A command sweeping +-10 deg at 0.5 Hz, inside the rate limit (the faults strike at 1.2 s, with the
// surface at about -6 deg and moving: at 1.0 s it would sit in the dead zone, where stuck looks floating).
double sweep(std::int64_t k) { return 10.0 * kRadPerDeg * std::sin(2.0 * kPi * 0.5 * static_cast<double>(k) * kDt); }

struct MonitorRun {
  std::vector<std::pair<std::int64_t, DiagnosisChange>> changes;
  SurfaceDiagnosis first_detection;
  double max_abs_residual_rad = 0.0;
};

// `steps` steps of the chain of `preset_name` with `fault` (none when nullptr) from onset_step on.
MonitorRun run(const std::string& preset_name, const FaultSpec* fault, std::int64_t steps,
               double (*command)(std::int64_t) = sweep) {
  const ActuatorPreset p = preset(preset_name);
  ActuatorChannel truth(elevon(), p);
  SurfaceMonitor monitor(elevon(), p, detection());
  MonitorRun r;
  for (std::int64_t k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * kDt;
    if (fault != nullptr && std::abs(t - fault->activation_s) < kDt / 2) {
      truth.set_fault_stage(std::make_unique<SurfaceFault>(*fault, elevon()));
    }
    const double u = command(k);
    const double gamma = truth.step(u, t, kDt).output_rad;
    const DiagnosisChange c = monitor.step(k, u, gamma, kDt);
    r.max_abs_residual_rad = std::max(r.max_abs_residual_rad, std::abs(monitor.diagnosis().residual_rad));
    if (c == DiagnosisChange::kNone) continue;
    if (c == DiagnosisChange::kDetected && r.changes.empty()) r.first_detection = monitor.diagnosis();
    r.changes.emplace_back(k, c);
  }
  return r;
}

FaultSpec fault(FaultType type, double at_s, double duration_s = 0.0) {
  FaultSpec f;
  f.type = type;
  f.activation_s = at_s;
  f.duration_s = duration_s;
  return f;
}

TEST(Fdir, HealthyChainsMatchTheirModelExactlyWithDeadZoneAndBacklash) {
  for (const char* p : {"none", "deadzone", "backlash"}) {
    const MonitorRun r = run(p, nullptr, 20000);
    EXPECT_TRUE(r.changes.empty()) << p << ": a healthy surface was diagnosed";
    EXPECT_EQ(r.max_abs_residual_rad, 0.0) << p;
  }
}

TEST(Fdir, EachFaultOfTheBankIsDetectedWithItsCondition) {
  struct Case {
    FaultSpec spec;
    SurfaceCondition expected;
  };
  FaultSpec loss = fault(FaultType::kLossOfEffectiveness, 1.2);
  loss.factor = 0.5;
  FaultSpec rate = fault(FaultType::kRateDegradation, 1.2);
  rate.factor = 0.1;
  const std::vector<Case> cases = {
      {fault(FaultType::kStuck, 1.2), SurfaceCondition::kStuck},
      {fault(FaultType::kFloat, 1.2), SurfaceCondition::kFloating},
      {fault(FaultType::kHardover, 1.2), SurfaceCondition::kHardover},
      {loss, SurfaceCondition::kLossOfEffectiveness},
      {rate, SurfaceCondition::kRateDegraded},
  };
  const FdirDetection d = detection();
  for (const Case& c : cases) {
    const MonitorRun r = run("deadzone", &c.spec, 4000);
    ASSERT_FALSE(r.changes.empty()) << fault_type_name(c.spec.type) << " never detected";
    EXPECT_EQ(r.changes[0].second, DiagnosisChange::kDetected);
    EXPECT_EQ(r.first_detection.condition, c.expected)
        << fault_type_name(c.spec.type) << " diagnosed " << condition_name(r.first_detection.condition);
    // Never before the onset, and no earlier than the persistence allows.
    EXPECT_GE(r.changes[0].first, 1200 + d.persistence_steps - 1) << fault_type_name(c.spec.type);
    EXPECT_EQ(r.first_detection.detected_step, r.changes[0].first);
  }
}

TEST(Fdir, EstimatesTheStuckAngleAndTheEffectiveness) {
  FaultSpec stuck = fault(FaultType::kStuck, 1.2);
  stuck.angle_rad = 4.0 * kRadPerDeg;
  const MonitorRun s = run("deadzone", &stuck, 3000);
  ASSERT_FALSE(s.changes.empty());
  EXPECT_EQ(s.first_detection.condition, SurfaceCondition::kStuck);
  EXPECT_NEAR(s.first_detection.stuck_position_rad, 4.0 * kRadPerDeg, 1e-12);
  const SurfaceAllocationHealth a = allocation_health(s.first_detection, preset("deadzone").slope);
  EXPECT_TRUE(a.position_fixed);

  FaultSpec loss = fault(FaultType::kLossOfEffectiveness, 1.2);
  loss.factor = 0.3;
  const MonitorRun l = run("backlash", &loss, 3000);
  ASSERT_FALSE(l.changes.empty());
  EXPECT_EQ(l.first_detection.condition, SurfaceCondition::kLossOfEffectiveness);
  EXPECT_NEAR(l.first_detection.effectiveness, 0.3, 1e-9) << "gamma = k * model exactly: the fit finds k";
  EXPECT_DOUBLE_EQ(allocation_health(l.first_detection, 1.0).effectiveness, l.first_detection.effectiveness);
}

TEST(Fdir, AFaultShorterThanThePersistenceIsNotADetection) {
  const FdirDetection d = detection();
  FaultSpec bias = fault(FaultType::kBias, 1.0, static_cast<double>(d.persistence_steps - 2) * kDt);
  bias.bias_rad = 2.0 * kRadPerDeg;
  const MonitorRun r = run("deadzone", &bias, 3000);
  EXPECT_TRUE(r.changes.empty()) << "a " << d.persistence_steps - 2 << "-step blip was diagnosed";
  EXPECT_GT(r.max_abs_residual_rad, d.residual_threshold_rad) << "the blip did fail its steps";
}

TEST(Fdir, AClearedFaultRecoversAfterTheRecoverySteps) {
  const FaultSpec stuck = fault(FaultType::kStuck, 1.0, 0.5);  // 1.0 s to 1.5 s
  const MonitorRun r = run("deadzone", &stuck, 4000);
  ASSERT_GE(r.changes.size(), 2u);
  EXPECT_EQ(r.changes[0].second, DiagnosisChange::kDetected);
  const auto recovered = std::find_if(r.changes.begin(), r.changes.end(),
                                      [](const auto& c) { return c.second == DiagnosisChange::kRecovered; });
  ASSERT_NE(recovered, r.changes.end()) << "the surface follows its model again after 1.5 s";
  EXPECT_GE(recovered->first, 1500 + detection().recovery_steps - 1);
  EXPECT_EQ(r.changes.back().second, DiagnosisChange::kRecovered) << "and stays healthy";
}

TEST(Fdir, AStuckSurfaceCommandedWhereItIsStaysDiagnosed) {
  // Once detected, a surface the command leaves alone (as a reconfigured allocator does) gives no
  // evidence of health: matching steps where the fault predicts the same do not count.
  FaultSpec stuck = fault(FaultType::kStuck, 1.2);
  stuck.angle_rad = 5.0 * kRadPerDeg;
  const auto command = [](std::int64_t k) {
    // Sweeps until 1.5 s, then holds the command that puts a healthy surface at 5 deg.
    static const double hold = command_holding(preset("deadzone"), 5.0 * kRadPerDeg);
    return k < 1500 ? sweep(k) : hold;
  };
  const MonitorRun r = run("deadzone", &stuck, 6000, +command);
  ASSERT_FALSE(r.changes.empty());
  EXPECT_EQ(r.changes[0].second, DiagnosisChange::kDetected);
  EXPECT_EQ(r.first_detection.condition, SurfaceCondition::kStuck);
  for (const auto& c : r.changes)
    EXPECT_NE(c.second, DiagnosisChange::kRecovered) << "recovered at step " << c.first << " while held where stuck";
}

TEST(Fdir, APauseRestartsTheModelWhereTheSurfaceIs) {
  const ActuatorPreset p = preset("backlash");
  ActuatorChannel truth(elevon(), p);
  SurfaceMonitor monitor(elevon(), p, detection());
  for (std::int64_t k = 0; k < 2000; ++k) {
    const double t = static_cast<double>(k) * kDt;
    if (k == 700) monitor.pause();
    // Steps 700..899 are not shown to the monitor (a fail-safe, or samples lost): the surface moves on.
    const double gamma = truth.step(sweep(k), t, kDt).output_rad;
    if (k >= 700 && k < 900) continue;
    EXPECT_EQ(monitor.step(k, sweep(k), gamma, kDt), DiagnosisChange::kNone) << "step " << k;
  }
}

TEST(Fdir, MetricsMatchDetectionsToTheInjectedFaults) {
  const std::vector<InjectedFault> injected = {
      {0, "stuck", 8000, -1}, {3, "float", 8000, 9000}, {4, "bias", 12000, -1}};
  std::vector<FdirDetectionRecord> detections = {
      {0, "stuck", 8131, {}, {}, {}},     // answers the stuck fault
      {1, "stuck", 8200, {}, {}, {}},     // no fault on right_elevon: false alarm
      {3, "floating", 9005, {}, {}, {}},  // within the grace after the float ended
  };
  const FdirMetrics m = fdir_metrics(detections, injected, 0.001, 10);
  ASSERT_EQ(m.detections.size(), 2u);
  EXPECT_EQ(m.detections[0].surface, 0);
  EXPECT_DOUBLE_EQ(*m.detections[0].latency_ms, 131.0);
  EXPECT_EQ(*m.detections[0].injected_type, "stuck");
  EXPECT_EQ(*m.detections[1].onset_step, 8000);
  ASSERT_EQ(m.false_alarms.size(), 1u);
  EXPECT_EQ(m.false_alarms[0].surface, 1);
  EXPECT_FALSE(m.false_alarms[0].latency_ms);
  ASSERT_EQ(m.missed.size(), 1u);
  EXPECT_EQ(m.missed[0].type, "bias");
}

TEST(Fdir, ConditionNamesRoundTrip) {
  for (int i = 0; i < kSurfaceConditions; ++i) {
    const auto c = static_cast<SurfaceCondition>(i);
    EXPECT_EQ(condition_from_name(condition_name(c)), c);
  }
  EXPECT_FALSE(condition_from_name("melted"));
}

}  // namespace
}  // namespace fcs::test
