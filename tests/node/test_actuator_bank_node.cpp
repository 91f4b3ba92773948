// ActuatorBankNode: the fail-safe's hold -> slew -> at fail-safe -> resume timing on a fake clock
// (its own wake-ups, one behind the loop's step);
// a command the fail-safe already answered; joining a running loop at rest; fault commands accepted
// and refused with their acknowledgement; the step equal to the actuator stage's.
#include "fcs/components.hpp"
#include "fcs/node/actuator_bank.hpp"

#include "node_harness.hpp"

namespace fcs::test {
namespace {

AxisVector bank_demand() { return (AxisVector() << 1.0, 2.0, 3.0).finished(); }

bus::SurfaceCommand command(const Scenario& s, std::int64_t k, const SurfaceVector& u) {
  AllocationResult a;
  a.u = u;
  node::Lineage from;
  from.r = (AxisVector() << 0.05, 0.0, 0.1).finished();
  from.v = bank_demand();
  return node::surface_command_sample(k, step_time(k, s.step_s), a, from);
}

// A fault command as fcs-fault sends it.
bus::FaultCommand fault_command(const std::string& surface, std::uint64_t id, const FaultSpec& spec,
                                bool clear = false) {
  return node::fault_command_sample(surface, id, clear, spec);
}

SurfaceVector deflected() { return (SurfaceVector() << 10.0, -10.0, 5.0, 20.0, 3.0).finished() * kRadPerDeg; }

struct BankRig {
  BankRig(const Scenario& s, bus::Mode mode) : node(s, mode, shipped_settings(), io) {
    node.publish_state = [this](const bus::SurfaceState& g) { states.push_back(g); };
    node.publish_health = [this](const bus::SurfaceHealth& h) { health.push_back(h); };
    node.set_input_deadline_ms(bus::topic::kSurfaceCommand, 5.0);
    node.start();
  }
  // What the service's loop does: run the node's wake-up once it is due.
  void wake() {
    if (const auto due = node.next_wakeup(); due && io.now() >= *due) node.on_wakeup(io.now());
  }
  FakeIo io;
  node::ActuatorBankNode node;
  std::vector<bus::SurfaceState> states;
  std::vector<bus::SurfaceHealth> health;
};

TEST(ActuatorBankNode, LockstepStepEqualsTheActuatorStageAndCarriesLineageAndHealth) {
  const Scenario s = load("fault-stuck-left-elevon-wls-reconfig");
  BankRig rig(s, bus::Mode::kLockstep);
  EXPECT_EQ(rig.health.size(), 5u) << "every surface's initial health";
  ActuatorStage stage = make_actuator_stage(s);
  const std::int64_t onset = static_cast<std::int64_t>(s.faults.at(0).spec.activation_s / s.step_s);
  for (std::int64_t k = 0; k < onset + 10; ++k) {
    rig.node.on_command(command(s, k, deflected()), rig.io.now());
    ASSERT_EQ(vec(rig.states.back().gamma), stage.step(deflected(), step_time(k, s.step_s), s.step_s)) << "step " << k;
  }
  const bus::SurfaceState& last = rig.states.back();
  EXPECT_EQ(vec(last.u), deflected());
  EXPECT_EQ(vec(last.v), bank_demand());
  EXPECT_TRUE(last.position_fixed[0]) << "the scenario's stuck left elevon, after its onset";
  EXPECT_FALSE(last.position_fixed[1]);
  // The change of health went out once, with the step it took effect at.
  int reports = 0;
  for (const auto& h : rig.health) {
    if (h.surface == "left_elevon" && h.position_fixed) {
      ++reports;
      EXPECT_EQ(h.detail, "fault stuck active");
      EXPECT_GE(h.step, onset);
    }
  }
  EXPECT_EQ(reports, 1);
}

TEST(ActuatorBankNode, FailsafeHoldsThenSlewsThenResumesOnTheFakeClock) {
  const Scenario s = load("paper-deadzone");
  BankRig rig(s, bus::Mode::kRealtime);
  std::int64_t k = 0;
  for (; k < 200; ++k, rig.io.advance_ms(1.0)) {
    EXPECT_FALSE(rig.node.next_wakeup()) << "no wake-ups while commands arrive";
    rig.node.on_command(command(s, k, deflected()), rig.io.now());
  }
  const SurfaceVector before = vec(rig.states.back().gamma);
  // Commands stop (the last, step 199, 1 ms ago); the loop's clock runs on: step k is due now.
  int holding_at = -1, slewing_at = -1, at_failsafe_at = -1;
  for (int ms = 0; ms < 1000 && at_failsafe_at < 0; ++ms, ++k, rig.io.advance_ms(1.0)) {
    if (ms >= 6) rig.node.input_deadline_missed(bus::topic::kSurfaceCommand);
    rig.wake();
    if (!rig.states.empty()) {
      ASSERT_LT(rig.states.back().step, k) << "never ahead of the plant's step";
    }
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
  const bus::SurfaceState& at = rig.states.back();
  EXPECT_TRUE(at.failsafe);
  for (int i = 0; i < kSurfaces; ++i) EXPECT_NEAR(at.gamma[i], 0.0, 1e-6) << "surface " << i;
  EXPECT_NE(before, vec(at.gamma));
  EXPECT_TRUE(rig.health.back().failsafe);
  // Commands return: the first one is behind the fail-safe's own steps (stale), then followed again.
  rig.node.on_command(command(s, 200, deflected()), rig.io.now());
  EXPECT_EQ(rig.io.rejections.back().verdict.reason, bus::Rejection::kStale);
  EXPECT_EQ(rig.io.state(), node::ServiceState::kRunning) << "resumed";
  EXPECT_EQ(rig.io.logged("fail-safe ended: surface commands returned at step 200"), 1);
  rig.node.on_command(command(s, k + 1, deflected()), rig.io.now());
  EXPECT_FALSE(rig.states.back().failsafe);
  EXPECT_EQ(rig.states.back().step, k + 1);
  EXPECT_FALSE(rig.node.next_wakeup()) << "the fail-safe's clock stops with the fail-safe";
}

TEST(ActuatorBankNode, RestartedBankJoinsAtRestAtItsFirstCommand) {
  const Scenario s = load("paper-deadzone");
  BankRig rig(s, bus::Mode::kRealtime);
  rig.node.on_command(command(s, 7000, deflected()), rig.io.now());
  ASSERT_EQ(rig.states.size(), 1u);
  EXPECT_EQ(rig.io.logged("joined the running loop at step 7000"), 1);
  // At rest at the command: every surface where its chain holds that command.
  ActuatorBank bank = make_actuator_bank(s);
  for (int i = 0; i < kSurfaces; ++i) bank.channel(i).start_at_rest(deflected()[i]);
  const SurfaceVector expected = bank.step(deflected(), step_time(7000, s.step_s), s.step_s);
  EXPECT_EQ(vec(rig.states[0].gamma), expected);
}

TEST(ActuatorBankNode, FaultCommandsAreScheduledOrRefusedAndAcknowledgedOnTheSurfaceHealth) {
  const Scenario s = load("paper-deadzone");
  BankRig rig(s, bus::Mode::kLockstep);
  FaultSpec stuck;
  stuck.type = FaultType::kStuck;
  stuck.activation_s = 0.002;
  rig.node.on_fault_command(fault_command("right_amt", 17, stuck));
  ASSERT_FALSE(rig.health.empty());
  EXPECT_EQ(rig.health.back().surface, "right_amt");
  EXPECT_EQ(rig.health.back().last_command_id, 17u);
  EXPECT_FALSE(rig.health.back().last_command_refused);
  EXPECT_EQ(rig.health.back().detail, "fault command 17: stuck scheduled at sim time 0.002 s");
  for (std::int64_t k = 0; k < 5; ++k) rig.node.on_command(command(s, k, deflected()), rig.io.now());
  EXPECT_TRUE(rig.states.back().position_fixed[4]);

  FaultSpec bad = stuck;
  bad.type = FaultType::kLossOfEffectiveness;
  bad.factor = 1.5;
  rig.node.on_fault_command(fault_command("right_amt", 18, bad));
  ASSERT_EQ(rig.io.rejections.size(), 1u);
  EXPECT_EQ(rig.io.rejections[0].topic, bus::topic::kFaultCommand);
  EXPECT_EQ(rig.io.rejections[0].verdict.reason, bus::Rejection::kOutOfRange);
  EXPECT_TRUE(rig.health.back().last_command_refused);
  EXPECT_EQ(rig.health.back().last_command_id, 18u);

  const std::size_t reports = rig.health.size();
  rig.node.on_fault_command(fault_command("canard", 19, stuck));
  EXPECT_EQ(rig.io.rejections.back().verdict.why, "fault command 19 for 'canard' refused: unknown surface 'canard'");
  EXPECT_EQ(rig.health.size(), reports) << "no surface to acknowledge on";

  rig.node.on_fault_command(fault_command("right_amt", 20, FaultSpec{}, true));
  rig.node.on_command(command(s, 5, deflected()), rig.io.now());
  EXPECT_FALSE(rig.states.back().position_fixed[4]);
  EXPECT_EQ(rig.health.back().surface, "right_amt");

  // A command the transport's value check refused and the node's own would pass (a stuck fault that
  // carries a factor outside the IDL's range): refused with the transport's reason, and acknowledged.
  bus::FaultCommand out_of_range = fault_command("left_amt", 21, stuck);
  out_of_range.factor = 2.0;
  const auto verdict = bus::check_values(out_of_range, bus::SampleLimits{3.14, 100.0, 10000.0});
  ASSERT_TRUE(verdict.has_value());
  rig.node.on_fault_command(out_of_range, verdict);
  EXPECT_EQ(rig.health.back().surface, "left_amt");
  EXPECT_EQ(rig.health.back().last_command_id, 21u);
  EXPECT_TRUE(rig.health.back().last_command_refused);
  EXPECT_NE(rig.health.back().detail.find("factor = 2 outside [0, 1]"), std::string::npos) << rig.health.back().detail;
}

}  // namespace
}  // namespace fcs::test
