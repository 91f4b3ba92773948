// ControllerNode: lockstep pairs x_k with r_k whichever comes second; realtime answers each state with
// the latest reference; a hot standby on the same samples stays bit for bit in step with the primary.
#include "fcs/components.hpp"
#include "fcs/node/controller.hpp"

#include "node_harness.hpp"

namespace fcs::test {
namespace {

StateVector some_state(std::int64_t k) {
  return (StateVector() << 0.01 * std::sin(0.01 * k), 0.002, 0.03 * std::cos(0.02 * k), -0.01, 0.004).finished();
}

bus::Reference reference_sample(const Scenario& s, std::int64_t k) {
  bus::Reference r;
  r.step = k;
  r.sim_time_s = step_time(k, s.step_s);
  r.r = to_array<kAxes>(reference());
  return r;
}

struct ControllerRig {
  ControllerRig(const Scenario& s, bus::Mode mode, const std::string& name = "controller")
      : node(name, s, mode, shipped_settings(), io) {
    node.publish_command = [this](const bus::VirtualCommand& v) { published.push_back(v); };
  }
  FakeIo io;
  node::ControllerNode node;
  std::vector<bus::VirtualCommand> published;
};

TEST(ControllerNode, LockstepWaitsForStateAndReferenceOfTheSameStep) {
  const Scenario s = load("paper-deadzone");
  ControllerRig rig(s, bus::Mode::kLockstep);
  rig.node.on_state(state_sample(s, 0, some_state(0)), rig.io.now());
  EXPECT_TRUE(rig.published.empty()) << "v_0 needs r_0";
  rig.node.on_reference(reference_sample(s, 0), rig.io.now());
  ASSERT_EQ(rig.published.size(), 1u);
  rig.node.on_reference(reference_sample(s, 1), rig.io.now());  // reference first this time
  EXPECT_EQ(rig.published.size(), 1u);
  rig.node.on_state(state_sample(s, 1, some_state(1)), rig.io.now());
  ASSERT_EQ(rig.published.size(), 2u);
  EXPECT_EQ(rig.published[1].step, 1);
  EXPECT_EQ(rig.published[1].r, reference_sample(s, 1).r);
}

TEST(ControllerNode, LockstepCommandsEqualTheControllerStepWithDt) {
  const Scenario s = load("paper-deadzone");
  ControllerRig rig(s, bus::Mode::kLockstep);
  std::unique_ptr<Controller> reference_controller = make_controller(s);
  for (std::int64_t k = 0; k < 500; ++k) {
    rig.node.on_reference(reference_sample(s, k), rig.io.now());
    rig.node.on_state(state_sample(s, k, some_state(k)), rig.io.now());
    ControllerDiagnostics d;
    const AxisVector v = reference_controller->step(some_state(k), reference(), s.step_s, &d);
    ASSERT_EQ(vec(rig.published.back().v), v) << "step " << k;
    ASSERT_EQ(rig.published.back().weight_norm, d.weight_norm);
  }
  EXPECT_EQ(rig.io.outputs.size(), 500u);
}

TEST(ControllerNode, RealtimeAnswersEachStateWithTheLatestReferenceOverTheStepsSinceTheLast) {
  const Scenario s = load("paper-deadzone");
  ControllerRig rig(s, bus::Mode::kRealtime);
  rig.node.on_state(state_sample(s, 0, some_state(0)), rig.io.now());
  EXPECT_TRUE(rig.published.empty()) << "no reference yet";
  rig.node.on_reference(reference_sample(s, 0), rig.io.now());
  EXPECT_TRUE(rig.published.empty()) << "realtime answers states, not references";
  rig.node.on_state(state_sample(s, 1, some_state(1)), rig.io.now());
  rig.node.on_state(state_sample(s, 4, some_state(4)), rig.io.now());  // steps 2, 3 lost on the way
  ASSERT_EQ(rig.published.size(), 2u);
  EXPECT_EQ(rig.published[1].step, 4);
  // The second command integrated over 3 steps: the same as a controller stepped with dt and 3 dt.
  std::unique_ptr<Controller> c = make_controller(s);
  const AxisVector r = reference();
  c->step(some_state(1), r, s.step_s, nullptr);
  EXPECT_EQ(vec(rig.published[1].v), c->step(some_state(4), r, 3 * s.step_s, nullptr));
}

TEST(ControllerNode, HotStandbyOnTheSameSamplesStaysInStepWithThePrimary) {
  const Scenario s = load("paper-deadzone");
  ControllerRig primary(s, bus::Mode::kRealtime, "controller");
  ControllerRig standby(s, bus::Mode::kRealtime, "controller_standby");
  for (std::int64_t k = 0; k < 2000; ++k) {
    for (ControllerRig* rig : {&primary, &standby}) {
      rig->node.on_reference(reference_sample(s, k), rig->io.now());
      rig->node.on_state(state_sample(s, k, some_state(k)), rig->io.now());
    }
  }
  ASSERT_EQ(primary.published.size(), standby.published.size());
  ASSERT_GT(primary.published.back().weight_norm, 0.0) << "the weights adapted";
  for (std::size_t i = 0; i < primary.published.size(); ++i) {
    ASSERT_EQ(primary.published[i].v, standby.published[i].v) << "step " << i;
    ASSERT_EQ(primary.published[i].weight_norm, standby.published[i].weight_norm);
  }
  // A takeover: the standby says it carries the commands once the primary is silent.
  standby.node.on_twin_silent("controller");
  EXPECT_EQ(standby.io.logged("the primary controller went silent; the readers take this standby's commands"), 1);
  primary.node.on_twin_silent("controller_standby");
  EXPECT_EQ(primary.io.logged("the hot standby went silent; this controller carries on alone"), 1);
}

TEST(ControllerNode, LogsTheWeightNormAtTheConfiguredPeriod) {
  const Scenario s = load("paper-deadzone");
  node::NodeSettings settings = shipped_settings();
  settings.weight_log_period_steps = 100;
  FakeIo io;
  node::ControllerNode n("controller", s, bus::Mode::kLockstep, settings, io);
  n.publish_command = [](const bus::VirtualCommand&) {};
  for (std::int64_t k = 0; k < 250; ++k) {
    n.on_reference(reference_sample(s, k), io.now());
    n.on_state(state_sample(s, k, some_state(k)), io.now());
  }
  EXPECT_EQ(io.logged("weight_norm"), 3);  // steps 0, 100, 200
  EXPECT_EQ(io.logged("controller: step 200 weight_norm"), 1);
}

}  // namespace
}  // namespace fcs::test
