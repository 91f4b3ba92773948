// FdirNode: one diagnosis per surface state in lockstep order, events at detection, nothing judged
// during a fail-safe; and the allocator that reconfigures from detection pairs v_k with the diagnosis
// of step k-1, as it pairs the truth's health.
#include "fcs/components.hpp"
#include "fcs/node/allocator.hpp"
#include "fcs/node/fdir.hpp"

#include "node_harness.hpp"

namespace fcs::test {
namespace {

Scenario fdir_scenario(const std::string& name = "fault-stuck-left-elevon-wls-detected") { return load(name); }

// The surface state of step k with every surface at gamma, having followed command u.
bus::SurfaceState state(const Scenario& s, std::int64_t k, const SurfaceVector& gamma, const SurfaceVector& u,
                        bool failsafe = false) {
  node::Lineage lineage;
  lineage.u = u;
  return node::surface_state_sample(k, step_time(k, s.step_s), gamma, failsafe, lineage);
}

struct FdirRig {
  explicit FdirRig(const Scenario& s, bus::Mode mode = bus::Mode::kLockstep)
      : scenario(s), bank(make_actuator_bank(s)), node(s, mode, shipped_settings(), io) {
    node.publish_diagnosis = [this](const bus::SurfaceDiagnosis& d) { published.push_back(d); };
  }
  // Step k of a healthy bank with command u, except surface 0 held at `stuck` when given.
  bus::SurfaceState step(std::int64_t k, const SurfaceVector& u, std::optional<double> stuck = std::nullopt) {
    SurfaceVector gamma = bank.step(u, step_time(k, scenario.step_s), scenario.step_s);
    if (stuck) gamma[0] = *stuck;
    return state(scenario, k, gamma, u);
  }
  Scenario scenario;
  ActuatorBank bank;
  FakeIo io;
  node::FdirNode node;
  std::vector<bus::SurfaceDiagnosis> published;
};

SurfaceVector ramp(std::int64_t k) { return SurfaceVector::Constant(0.1 + 1e-4 * static_cast<double>(k)); }

TEST(FdirNode, AnswersEveryStepAndRaisesAnEventAtTheDetection) {
  FdirRig rig(fdir_scenario());
  const int persistence = rig.scenario.fdir.detection.persistence_steps;
  for (std::int64_t k = 0; k < 100; ++k) rig.node.on_surface_state(rig.step(k, ramp(k)), rig.io.now());
  ASSERT_EQ(rig.published.size(), 100u);
  EXPECT_TRUE(rig.io.events.empty()) << rig.io.events[0].text;
  // The left elevon stops following from step 100 on.
  const double held = rig.published.back().position_rad[0];
  for (std::int64_t k = 100; k < 200; ++k) rig.node.on_surface_state(rig.step(k, ramp(k), held), rig.io.now());
  ASSERT_EQ(rig.io.events.size(), 1u);
  const node::EventRecord& e = rig.io.events[0];
  EXPECT_EQ(e.id, fcs::EventId::kFaultDetected);
  EXPECT_EQ(e.source, "fdir");
  EXPECT_EQ(e.surface, 0);
  EXPECT_EQ(e.condition, "stuck");
  EXPECT_GE(e.step, 100 + persistence - 1);
  const SurfaceDiagnosis d = node::diagnoses_of(rig.published.back())[0];
  EXPECT_EQ(d.condition, SurfaceCondition::kStuck);
  EXPECT_EQ(d.detected_step, e.step);
  EXPECT_EQ(d.stuck_position_rad, held);
  for (int i = 1; i < kSurfaces; ++i)
    EXPECT_EQ(node::diagnoses_of(rig.published.back())[static_cast<std::size_t>(i)].condition,
              SurfaceCondition::kHealthy);
  ASSERT_EQ(rig.node.detections().size(), 1u);
  EXPECT_EQ(rig.node.detections()[0].detection_step, e.step);
}

TEST(FdirNode, LockstepRejectsStaleDuplicateAndOutOfSequenceSamples) {
  FdirRig rig(fdir_scenario());
  rig.node.on_surface_state(rig.step(0, ramp(0)), rig.io.now());
  const bus::SurfaceState one = rig.step(1, ramp(1));
  rig.node.on_surface_state(one, rig.io.now());
  rig.node.on_surface_state(one, rig.io.now());  // duplicate
  rig.node.on_surface_state(state(rig.scenario, 0, SurfaceVector::Zero(), SurfaceVector::Zero()),
                            rig.io.now());  // stale
  rig.node.on_surface_state(state(rig.scenario, 5, SurfaceVector::Zero(), SurfaceVector::Zero()),
                            rig.io.now());  // ahead
  EXPECT_EQ(rig.published.size(), 2u);
  ASSERT_EQ(rig.io.rejections.size(), 3u);
  EXPECT_EQ(rig.io.rejections[0].verdict.reason, bus::Rejection::kDuplicate);
  EXPECT_EQ(rig.io.rejections[1].verdict.reason, bus::Rejection::kStale);
  EXPECT_EQ(rig.io.rejections[2].verdict.reason, bus::Rejection::kOutOfSequence);
}

TEST(FdirNode, NothingIsJudgedDuringAFailsafe) {
  FdirRig rig(fdir_scenario(), bus::Mode::kRealtime);
  for (std::int64_t k = 0; k < 50; ++k) rig.node.on_surface_state(rig.step(k, ramp(k)), rig.io.now());
  // Fail-safe: the bank drives the surfaces by its own command, which the samples carry; the FDIR
  // neither judges these steps nor the first step after them.
  for (std::int64_t k = 50; k < 150; ++k) {
    const SurfaceVector u = SurfaceVector::Zero();
    const SurfaceVector gamma = rig.bank.step(u, step_time(k, rig.scenario.step_s), rig.scenario.step_s);
    rig.node.on_surface_state(state(rig.scenario, k, gamma, ramp(k), true), rig.io.now());
  }
  for (std::int64_t k = 150; k < 300; ++k) rig.node.on_surface_state(rig.step(k, ramp(k)), rig.io.now());
  EXPECT_TRUE(rig.io.events.empty()) << rig.io.events[0].text;
  EXPECT_EQ(rig.published.size(), 300u);
}

TEST(FdirNode, RealtimeStepsNotSeenRestartTheModels) {
  Scenario s = fdir_scenario();
  FdirRig rig(s, bus::Mode::kRealtime);
  std::int64_t k = 0;
  for (; k < 40; ++k) rig.node.on_surface_state(rig.step(k, ramp(k)), rig.io.now());
  // Steps 40..59 reach the bank but not the FDIR (realtime keeps the newest sample).
  for (; k < 60; ++k) rig.step(k, ramp(k));
  for (; k < 200; ++k) rig.node.on_surface_state(rig.step(k, ramp(k)), rig.io.now());
  EXPECT_TRUE(rig.io.events.empty()) << rig.io.events[0].text;
}

struct DetectedAllocatorRig {
  explicit DetectedAllocatorRig(const Scenario& s) : node(s, bus::Mode::kLockstep, shipped_settings(), io) {
    node.publish_command = [this](const bus::SurfaceCommand& u) { published.push_back(u); };
  }
  FakeIo io;
  node::AllocatorNode node;
  std::vector<bus::SurfaceCommand> published;
};

bus::VirtualCommand unreferenced_command(const Scenario& s, std::int64_t k) {
  return node::virtual_command_sample(k, step_time(k, s.step_s), demand(), ControllerDiagnostics{}, AxisVector::Zero());
}

// Every surface healthy, but the left elevon stuck at 5 deg when `stuck`.
std::array<SurfaceDiagnosis, kSurfaces> diagnoses(bool stuck) {
  std::array<SurfaceDiagnosis, kSurfaces> d{};
  if (stuck) {
    d[0].condition = SurfaceCondition::kStuck;
    d[0].position_rad = d[0].stuck_position_rad = 5.0 * kRadPerDeg;
  }
  return d;
}

bus::SurfaceDiagnosis diagnosis(const Scenario& s, std::int64_t k, bool stuck) {
  return node::diagnosis_sample(k, step_time(k, s.step_s), diagnoses(stuck), -1);
}

TEST(AllocatorNodeDetected, PairsStepKWithTheDiagnosisOfStepKMinusOneAndIgnoresTheTruth) {
  const Scenario s = fdir_scenario();
  DetectedAllocatorRig rig(s);
  rig.node.on_virtual_command(unreferenced_command(s, 0), rig.io.now());
  ASSERT_EQ(rig.published.size(), 1u);
  rig.node.on_virtual_command(unreferenced_command(s, 1), rig.io.now());
  // The truth's health on surface_state does not release it: only the diagnosis does.
  bus::SurfaceState truth = state(s, 0, SurfaceVector::Zero(), SurfaceVector::Zero());
  truth.position_fixed[1] = true;
  rig.node.on_surface_state(truth, rig.io.now());
  EXPECT_EQ(rig.published.size(), 1u) << "v_1 waits for the diagnosis of step 0";
  rig.node.on_surface_diagnosis(diagnosis(s, 0, true), rig.io.now());
  ASSERT_EQ(rig.published.size(), 2u);
  // The same as allocating around the diagnosis directly, bit for bit.
  AllocationStage stage = make_allocation_stage(s);
  stage.allocate(demand(), s.step_s);
  stage.set_health(0, allocation_health(diagnoses(true)[0], s.actuator.slope));
  EXPECT_EQ(vec(rig.published[1].u), stage.allocate(demand(), s.step_s).u);
}

TEST(AllocatorNodeDetected, TheResponseSwitchesThePresetOnceAndSaysSo) {
  Scenario s = fdir_scenario();
  s.fdir = config::load_fdir((config_dir() / "fdir" / "wls-fault-tolerant-response.yaml").string());
  DetectedAllocatorRig rig(s);
  for (std::int64_t k = 0; k < 4; ++k) {
    rig.node.on_virtual_command(unreferenced_command(s, k), rig.io.now());
    rig.node.on_surface_diagnosis(diagnosis(s, k, k >= 2), rig.io.now());
  }
  ASSERT_EQ(rig.io.events.size(), 1u);
  EXPECT_EQ(rig.io.events[0].id, fcs::EventId::kAllocatorSwitched);
  EXPECT_EQ(rig.io.events[0].step, 2);
  EXPECT_NE(rig.io.events[0].text.find("wls to wls_fault_tolerant"), std::string::npos) << rig.io.events[0].text;
}

}  // namespace
}  // namespace fcs::test
