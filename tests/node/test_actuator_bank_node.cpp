// ActuatorBankNode: the fail-safe's hold -> slew -> at fail-safe -> resume timing on a fake clock;
// a command the fail-safe already answered; joining a running loop at rest; fault commands accepted
// and refused with their acknowledgement; the step equal to the actuator stage's.
#include "fcs/closed_loop.hpp"
#include "fcs/node/actuator_bank.hpp"

#include "node_harness.hpp"

namespace fcs::test {
namespace {

node::SurfaceCommandSample command(const Scenario& s, std::int64_t k, const SurfaceVector& u) {
  node::SurfaceCommandSample c;
  c.step = k;
  c.t_s = step_time(k, s.step_s);
  c.allocation.u = u;
  c.lineage.r = (AxisVector() << 0.05, 0.0, 0.1).finished();
  c.lineage.v = (AxisVector() << 1.0, 2.0, 3.0).finished();
  return c;
}

SurfaceVector deflected() { return (SurfaceVector() << 10.0, -10.0, 5.0, 20.0, 3.0).finished() * kRadPerDeg; }

struct BankRig {
  BankRig(const Scenario& s, node::Mode mode) : node(s, mode, node::NodeSettings{}, io) {
    node.publish_state = [this](const node::SurfaceStateSample& g) { states.push_back(g); };
    node.publish_health = [this](const node::SurfaceHealthReport& h) { health.push_back(h); };
    node.set_input_deadline_ms(node::topic::kSurfaceCommand, 5.0);
    node.start();
  }
  FakeIo io;
  node::ActuatorBankNode node;
  std::vector<node::SurfaceStateSample> states;
  std::vector<node::SurfaceHealthReport> health;
};

TEST(ActuatorBankNode, LockstepStepEqualsTheActuatorStageAndCarriesLineageAndHealth) {
  const Scenario s = load("fault-stuck-left-elevon-wls-reconfig");
  BankRig rig(s, node::Mode::kLockstep);
  EXPECT_EQ(rig.health.size(), 5u) << "every surface's initial health";
  ActuatorStage stage = make_actuator_stage(s);
  const std::int64_t onset = static_cast<std::int64_t>(s.faults.at(0).spec.activation_s / s.step_s);
  for (std::int64_t k = 0; k < onset + 10; ++k) {
    rig.node.on_command(command(s, k, deflected()), rig.io.now());
    ASSERT_EQ(rig.states.back().gamma, stage.step(deflected(), step_time(k, s.step_s), s.step_s)) << "step " << k;
  }
  const node::SurfaceStateSample& last = rig.states.back();
  EXPECT_EQ(last.lineage.u, deflected());
  EXPECT_EQ(last.lineage.v, command(s, 0, deflected()).lineage.v);
  EXPECT_TRUE(last.position_fixed[0]) << "the scenario's stuck left elevon, after its onset";
  EXPECT_FALSE(last.position_fixed[1]);
  // The change of health went out once, with the step it took effect at.
  int reports = 0;
  for (const auto& h : rig.health) {
    if (h.surface == 0 && h.position_fixed) {
      ++reports;
      EXPECT_EQ(h.detail, "fault stuck active");
      EXPECT_GE(h.step, onset);
    }
  }
  EXPECT_EQ(reports, 1);
}

TEST(ActuatorBankNode, FailsafeHoldsThenSlewsThenResumesOnTheFakeClock) {
  const Scenario s = load("paper-deadzone");
  BankRig rig(s, node::Mode::kRealtime);
  std::int64_t k = 0;
  for (; k < 200; ++k, rig.io.advance_ms(1.0)) {
    rig.node.on_state(state_sample(s, k), rig.io.now());
    rig.node.on_command(command(s, k, deflected()), rig.io.now());
  }
  const SurfaceVector before = rig.states.back().gamma;
  // Commands stop; aircraft states go on every ms.
  const node::TimePoint stopped = rig.io.now();
  int holding_at = -1, slewing_at = -1, at_failsafe_at = -1;
  for (int ms = 0; ms < 1000 && at_failsafe_at < 0; ++ms, ++k, rig.io.advance_ms(1.0)) {
    if (ms >= 6) rig.node.input_deadline_missed(node::topic::kSurfaceCommand);
    rig.node.on_state(state_sample(s, k), rig.io.now());
    const auto& last = rig.io.states;
    if (!last.empty() && holding_at < 0 && last.back().detail.find("holding") != std::string::npos) holding_at = ms;
    if (!last.empty() && slewing_at < 0 && last.back().detail.find("slewing") != std::string::npos) slewing_at = ms;
    if (!last.empty() && last.back().detail == "every surface at its fail-safe position") at_failsafe_at = ms;
  }
  EXPECT_EQ(holding_at, 6) << "the first miss after the deadline";
  // While holding, the surfaces stay put: no surface state is produced.
  // After failsafe_hold_ms (the clock's seconds as doubles may put the 50 ms one tick later).
  EXPECT_NEAR(slewing_at, 6 + 50, 1);
  ASSERT_GT(at_failsafe_at, slewing_at);
  // Slewing at the rate limit: 20 deg of AMT at 150 deg/s takes ~133 ms; the pitch flap's 5 deg at 50 deg/s 100 ms.
  EXPECT_NEAR(at_failsafe_at - slewing_at, 134, 3);
  EXPECT_EQ(rig.io.state(), node::ServiceState::kFailsafe);
  const node::SurfaceStateSample& at = rig.states.back();
  EXPECT_TRUE(at.failsafe);
  for (int i = 0; i < kSurfaces; ++i) EXPECT_NEAR(at.gamma[i], 0.0, 1e-6) << "surface " << i;
  EXPECT_NE(before, at.gamma);
  EXPECT_TRUE(rig.health.back().failsafe);
  // Commands return: the first one is behind the fail-safe's own steps (stale), then followed again.
  rig.node.on_command(command(s, 200, deflected()), rig.io.now());
  EXPECT_EQ(rig.io.rejections.back().verdict.reason, node::Rejection::kStale);
  EXPECT_EQ(rig.io.state(), node::ServiceState::kRunning) << "resumed";
  EXPECT_EQ(rig.io.logged("fail-safe ended: surface commands returned at step 200"), 1);
  rig.node.on_command(command(s, k + 1, deflected()), rig.io.now());
  EXPECT_FALSE(rig.states.back().failsafe);
  EXPECT_EQ(rig.states.back().step, k + 1);
  (void)stopped;
}

TEST(ActuatorBankNode, RestartedBankJoinsAtRestAtItsFirstCommand) {
  const Scenario s = load("paper-deadzone");
  BankRig rig(s, node::Mode::kRealtime);
  rig.node.on_command(command(s, 7000, deflected()), rig.io.now());
  ASSERT_EQ(rig.states.size(), 1u);
  EXPECT_EQ(rig.io.logged("joined the running loop at step 7000"), 1);
  // At rest at the command: every surface where its chain holds that command.
  ActuatorBank bank = make_actuator_bank(s);
  for (int i = 0; i < kSurfaces; ++i) bank.channel(i).start_at_rest(deflected()[i]);
  const SurfaceVector expected = bank.step(deflected(), step_time(7000, s.step_s), s.step_s);
  EXPECT_EQ(rig.states[0].gamma, expected);
}

TEST(ActuatorBankNode, FaultCommandsAreScheduledOrRefusedAndAcknowledgedOnTheSurfaceHealth) {
  const Scenario s = load("paper-deadzone");
  BankRig rig(s, node::Mode::kLockstep);
  node::FaultCommandSample stuck;
  stuck.surface_name = "right_amt";
  stuck.surface = 4;
  stuck.command_id = 17;
  stuck.spec.type = FaultType::kStuck;
  stuck.spec.activation_s = 0.002;
  stuck.spec.id = "17";
  rig.node.on_fault_command(stuck);
  ASSERT_FALSE(rig.health.empty());
  EXPECT_EQ(rig.health.back().surface, 4);
  EXPECT_EQ(rig.health.back().last_command_id, 17u);
  EXPECT_FALSE(rig.health.back().last_command_refused);
  EXPECT_EQ(rig.health.back().detail, "fault command 17: stuck scheduled at sim time 0.002 s");
  for (std::int64_t k = 0; k < 5; ++k) rig.node.on_command(command(s, k, deflected()), rig.io.now());
  EXPECT_TRUE(rig.states.back().position_fixed[4]);

  node::FaultCommandSample bad = stuck;
  bad.command_id = 18;
  bad.spec.type = FaultType::kLossOfEffectiveness;
  bad.spec.factor = 1.5;
  rig.node.on_fault_command(bad);
  ASSERT_EQ(rig.io.rejections.size(), 1u);
  EXPECT_EQ(rig.io.rejections[0].topic, node::topic::kFaultCommand);
  EXPECT_EQ(rig.io.rejections[0].verdict.reason, node::Rejection::kOutOfRange);
  EXPECT_TRUE(rig.health.back().last_command_refused);
  EXPECT_EQ(rig.health.back().last_command_id, 18u);

  node::FaultCommandSample unknown;
  unknown.surface_name = "canard";
  unknown.command_id = 19;
  unknown.error = "unknown surface 'canard'";
  const std::size_t reports = rig.health.size();
  rig.node.on_fault_command(unknown);
  EXPECT_EQ(rig.io.rejections.back().verdict.why, "fault command 19 for 'canard' refused: unknown surface 'canard'");
  EXPECT_EQ(rig.health.size(), reports) << "no surface to acknowledge on";

  node::FaultCommandSample clear;
  clear.surface_name = "right_amt";
  clear.surface = 4;
  clear.command_id = 20;
  clear.clear = true;
  rig.node.on_fault_command(clear);
  rig.node.on_command(command(s, 5, deflected()), rig.io.now());
  EXPECT_FALSE(rig.states.back().position_fixed[4]);
  EXPECT_EQ(rig.health.back().surface, 4);
}

}  // namespace
}  // namespace fcs::test
