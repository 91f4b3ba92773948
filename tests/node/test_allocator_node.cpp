// AllocatorNode: lockstep allocates step k only with the health after actuator step k-1; realtime
// holds the command that keeps the surfaces where they last reported while surface_state is missing,
// and restarts its rate box from the surfaces when it joins a running loop or its input returns.
#include "fcs/actuator.hpp"
#include "fcs/closed_loop.hpp"
#include "fcs/node/allocator.hpp"

#include "node_harness.hpp"

namespace fcs::test {
namespace {

node::VirtualCommandSample command(const Scenario& s, std::int64_t k, double roll = 2.0) {
  node::VirtualCommandSample v;
  v.step = k;
  v.t_s = step_time(k, s.step_s);
  v.v = (AxisVector() << roll, -1.0, 0.5).finished();
  v.r = (AxisVector() << 0.05, 0.0, 0.1).finished();
  return v;
}

node::SurfaceStateSample surfaces(const Scenario& s, std::int64_t k, const SurfaceVector& gamma) {
  node::SurfaceStateSample g;
  g.step = k;
  g.t_s = step_time(k, s.step_s);
  g.gamma = gamma;
  return g;
}

struct AllocatorRig {
  AllocatorRig(const Scenario& s, node::Mode mode) : node(s, mode, node::NodeSettings{}, io) {
    node.publish_command = [this](const node::SurfaceCommandSample& u) { published.push_back(u); };
  }
  FakeIo io;
  node::AllocatorNode node;
  std::vector<node::SurfaceCommandSample> published;
};

TEST(AllocatorNode, LockstepWithReconfigurationWaitsForTheHealthOfThePreviousStep) {
  const Scenario s = load("fault-stuck-left-elevon-wls-reconfig");
  ASSERT_TRUE(s.allocator.reconfigures());
  AllocatorRig rig(s, node::Mode::kLockstep);
  rig.node.on_virtual_command(command(s, 0), rig.io.now());
  ASSERT_EQ(rig.published.size(), 1u) << "step 0 needs no health";
  rig.node.on_virtual_command(command(s, 1), rig.io.now());
  EXPECT_EQ(rig.published.size(), 1u) << "v_1 arrived before the health after step 0: it waits";
  // The health after step 0: the left elevon stuck at 5 deg.
  node::SurfaceStateSample g = surfaces(s, 0, SurfaceVector::Zero());
  g.position_fixed[0] = true;
  g.fixed_position_rad[0] = 5.0 * kRadPerDeg;
  rig.node.on_surface_state(g, rig.io.now());
  ASSERT_EQ(rig.published.size(), 2u) << "the pending v_1 is allocated once its health is in";
  // The same two steps through the allocation stage with that health: the same command, bit for bit.
  AllocationStage stage = make_allocation_stage(s);
  stage.allocate(command(s, 0).v, s.step_s);
  SurfaceHealth h;
  h.position_fixed = true;
  h.fixed_position_rad = 5.0 * kRadPerDeg;
  stage.set_health(0, allocation_health(h, s.actuator.slope));
  EXPECT_EQ(rig.published[1].allocation.u, stage.allocate(command(s, 1).v, s.step_s).u);
  EXPECT_EQ(rig.published[1].lineage.v, command(s, 1).v);
  EXPECT_EQ(rig.published[1].lineage.r, command(s, 1).r);
}

TEST(AllocatorNode, LockstepWithoutReconfigurationAllocatesAtOnce) {
  const Scenario s = load("paper-deadzone");
  AllocatorRig rig(s, node::Mode::kLockstep);
  for (std::int64_t k = 0; k < 5; ++k) rig.node.on_virtual_command(command(s, k), rig.io.now());
  EXPECT_EQ(rig.published.size(), 5u);
}

TEST(AllocatorNode, RealtimeHoldsTheCommandThatKeepsTheSurfacesWhereTheyLastReported) {
  const Scenario s = load("paper-deadzone");
  AllocatorRig rig(s, node::Mode::kRealtime);
  rig.node.set_input_deadline_ms(node::topic::kSurfaceState, 5.0);
  const SurfaceVector gamma = (SurfaceVector() << 0.02, -0.03, 0.01, 0.05, 0.0).finished();
  rig.node.on_virtual_command(command(s, 0), rig.io.now());
  rig.node.on_surface_state(surfaces(s, 0, gamma), rig.io.now());
  // surface_state stops; virtual commands go on every ms.
  std::int64_t k = 1;
  for (; k <= 30; ++k) {
    rig.io.advance_ms(1.0);
    if (k == 6) rig.node.input_deadline_missed(node::topic::kSurfaceState);
    rig.node.on_virtual_command(command(s, k, 2.0 + 0.1 * static_cast<double>(k)), rig.io.now());
  }
  ASSERT_TRUE(rig.node.input_lost(node::topic::kSurfaceState));
  // Held from the first command 20 ms (surface_state_hold_after_ms) after the last surface state.
  const auto& held = rig.published.back();
  for (int i = 0; i < kSurfaces; ++i) EXPECT_EQ(held.allocation.u[i], command_holding(s.actuator, gamma[i]));
  EXPECT_NE(rig.published[19].allocation.u, held.allocation.u) << "step 19: 19 ms, still allocating";
  EXPECT_EQ(rig.published[20].allocation.u, held.allocation.u) << "step 20: 20 ms without surface_state";
  EXPECT_EQ(rig.io.logged("allocator: fcs/surface_state missing for 20.0 ms: holding the command"), 1)
      << rig.io.all_logs();
  EXPECT_EQ(held.lineage.v, command(s, 30, 5.0).v) << "the lineage is still the command's own";
  // surface_state returns: allocating again.
  rig.io.advance_ms(1.0);
  rig.node.on_surface_state(surfaces(s, 31, gamma), rig.io.now());
  rig.node.on_virtual_command(command(s, 31), rig.io.now());
  EXPECT_EQ(rig.io.logged("fcs/surface_state returned; allocating again"), 1);
  EXPECT_NE(rig.published.back().allocation.u, held.allocation.u);
}

TEST(AllocatorNode, RealtimeRestartedAllocatorStartsItsRateBoxFromTheSurfaces) {
  const Scenario s = load("paper-deadzone");
  AllocatorRig rig(s, node::Mode::kRealtime);
  const SurfaceVector gamma = (SurfaceVector() << 0.1, -0.1, 0.05, 0.2, 0.01).finished();
  // Joining at step 5000: the surfaces are reported first, then the first command comes.
  rig.node.on_surface_state(surfaces(s, 4999, gamma), rig.io.now());
  rig.node.on_virtual_command(command(s, 5000), rig.io.now());
  ASSERT_EQ(rig.published.size(), 1u);
  EXPECT_EQ(rig.io.logged("rate box of step 5000 restarted from the surfaces' positions of step 4999"), 1);
  AllocationStage stage = make_allocation_stage(s);
  SurfaceVector u;
  for (int i = 0; i < kSurfaces; ++i) u[i] = command_holding(s.actuator, gamma[i]);
  stage.restart_from(u);
  EXPECT_EQ(rig.published[0].allocation.u, stage.allocate(command(s, 5000).v, s.step_s).u);
}

TEST(AllocatorNode, RealtimeVirtualCommandBackAfterAGapRestartsTheBox) {
  const Scenario s = load("paper-deadzone");
  AllocatorRig rig(s, node::Mode::kRealtime);
  rig.node.set_input_deadline_ms(node::topic::kVirtualCommand, 5.0);
  rig.node.on_surface_state(surfaces(s, 0, SurfaceVector::Zero()), rig.io.now());
  rig.node.on_virtual_command(command(s, 0), rig.io.now());
  rig.io.advance_ms(50.0);
  rig.node.input_deadline_missed(node::topic::kVirtualCommand);
  rig.node.on_surface_state(surfaces(s, 49, SurfaceVector::Constant(0.01)), rig.io.now());
  rig.node.on_virtual_command(command(s, 50), rig.io.now());
  EXPECT_EQ(rig.io.logged("fcs/virtual_command from controller back after 50.0 ms"), 1) << rig.io.all_logs();
  EXPECT_EQ(rig.io.logged("rate box of step 50 restarted from the surfaces' positions of step 49"), 1);
}

}  // namespace
}  // namespace fcs::test
