// AllocatorNode: lockstep allocates step k only with the health after actuator step k-1; realtime
// holds the command that keeps the surfaces where they last reported while surface_state is missing,
// and restarts its rate box from the surfaces when it joins a running loop or its input returns.
#include "fcs/actuator.hpp"
#include "fcs/components.hpp"
#include "fcs/node/allocator.hpp"

#include "node_harness.hpp"

namespace fcs::test {
namespace {

bus::VirtualCommand command(const Scenario& s, std::int64_t k, double roll = 2.0) {
  return node::virtual_command_sample(k, step_time(k, s.step_s), demand(roll), ControllerDiagnostics{}, reference());
}

bus::SurfaceState surfaces(const Scenario& s, std::int64_t k, const SurfaceVector& gamma) {
  return node::surface_state_sample(k, step_time(k, s.step_s), gamma, false, node::Lineage{});
}

struct AllocatorRig {
  AllocatorRig(const Scenario& s, bus::Mode mode) : node(s, mode, shipped_settings(), io) {
    node.publish_command = [this](const bus::SurfaceCommand& u) { published.push_back(u); };
  }
  FakeIo io;
  node::AllocatorNode node;
  std::vector<bus::SurfaceCommand> published;
};

TEST(AllocatorNode, LockstepWithReconfigurationWaitsForTheHealthOfThePreviousStep) {
  const Scenario s = load("fault-stuck-left-elevon-wls-reconfig");
  ASSERT_TRUE(s.allocator.reconfigures());
  AllocatorRig rig(s, bus::Mode::kLockstep);
  rig.node.on_virtual_command(command(s, 0), rig.io.now());
  ASSERT_EQ(rig.published.size(), 1u) << "step 0 needs no health";
  rig.node.on_virtual_command(command(s, 1), rig.io.now());
  EXPECT_EQ(rig.published.size(), 1u) << "v_1 arrived before the health after step 0: it waits";
  // The health after step 0: the left elevon stuck at 5 deg.
  bus::SurfaceState g = surfaces(s, 0, SurfaceVector::Zero());
  g.position_fixed[0] = true;
  g.fixed_position_rad[0] = 5.0 * kRadPerDeg;
  rig.node.on_surface_state(g, rig.io.now());
  ASSERT_EQ(rig.published.size(), 2u) << "the pending v_1 is allocated once its health is in";
  // The same two steps through the allocation stage with that health: the same command, bit for bit.
  AllocationStage stage = make_allocation_stage(s);
  stage.allocate(demand(), s.step_s);
  SurfaceHealth h;
  h.position_fixed = true;
  h.fixed_position_rad = 5.0 * kRadPerDeg;
  stage.set_health(0, allocation_health(h, s.actuator.slope));
  EXPECT_EQ(vec(rig.published[1].u), stage.allocate(demand(), s.step_s).u);
  EXPECT_EQ(rig.published[1].v, command(s, 1).v);
  EXPECT_EQ(rig.published[1].r, command(s, 1).r);
}

TEST(AllocatorNode, LockstepWithoutReconfigurationAllocatesAtOnce) {
  const Scenario s = load("paper-deadzone");
  AllocatorRig rig(s, bus::Mode::kLockstep);
  for (std::int64_t k = 0; k < 5; ++k) rig.node.on_virtual_command(command(s, k), rig.io.now());
  EXPECT_EQ(rig.published.size(), 5u);
}

TEST(AllocatorNode, RealtimeHoldsTheCommandThatKeepsTheSurfacesWhereTheyLastReported) {
  const Scenario s = load("paper-deadzone");
  AllocatorRig rig(s, bus::Mode::kRealtime);
  rig.node.set_input_deadline_ms(bus::topic::kSurfaceState, 5.0);
  const SurfaceVector gamma = (SurfaceVector() << 0.02, -0.03, 0.01, 0.05, 0.0).finished();
  rig.node.on_virtual_command(command(s, 0), rig.io.now());
  rig.node.on_surface_state(surfaces(s, 0, gamma), rig.io.now());
  // surface_state stops; virtual commands go on every ms, until 10 ms past surface_state_hold_after_ms.
  const auto hold_ms = static_cast<std::int64_t>(shipped_settings().surface_state_hold_after_ms);
  const std::int64_t last = hold_ms + 10;
  std::int64_t k = 1;
  for (; k <= last; ++k) {
    rig.io.advance_ms(1.0);
    if (k == 6) rig.node.input_deadline_missed(bus::topic::kSurfaceState);
    rig.node.on_virtual_command(command(s, k, 2.0 + 0.1 * static_cast<double>(k)), rig.io.now());
  }
  ASSERT_TRUE(rig.node.input_lost(bus::topic::kSurfaceState));
  // Held from the first command surface_state_hold_after_ms after the last surface state.
  const auto& held = rig.published.back();
  for (int i = 0; i < kSurfaces; ++i)
    EXPECT_EQ(held.u[static_cast<std::size_t>(i)], command_holding(s.actuator, gamma[i]));
  const auto at = [&](std::int64_t step) { return rig.published[static_cast<std::size_t>(step)].u; };
  EXPECT_NE(at(hold_ms - 1), held.u) << "still allocating just before the hold";
  EXPECT_EQ(at(hold_ms), held.u) << "held once surface_state is missing for surface_state_hold_after_ms";
  EXPECT_EQ(rig.io.logged("allocator: fcs/surface_state missing for " + std::to_string(hold_ms) +
                          ".0 ms: holding the command"),
            1)
      << rig.io.all_logs();
  EXPECT_EQ(held.v, command(s, last, 2.0 + 0.1 * static_cast<double>(last)).v)
      << "the lineage is still the command's own";
  // surface_state returns: allocating again.
  rig.io.advance_ms(1.0);
  rig.node.on_surface_state(surfaces(s, last + 1, gamma), rig.io.now());
  rig.node.on_virtual_command(command(s, last + 1), rig.io.now());
  EXPECT_EQ(rig.io.logged("fcs/surface_state returned; allocating again"), 1);
  EXPECT_NE(rig.published.back().u, held.u);
}

TEST(AllocatorNode, RealtimeRestartedAllocatorStartsItsRateBoxFromTheSurfaces) {
  const Scenario s = load("paper-deadzone");
  AllocatorRig rig(s, bus::Mode::kRealtime);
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
  EXPECT_EQ(vec(rig.published[0].u), stage.allocate(demand(), s.step_s).u);
}

TEST(AllocatorNode, RealtimeVirtualCommandBackAfterAGapRestartsTheBox) {
  const Scenario s = load("paper-deadzone");
  AllocatorRig rig(s, bus::Mode::kRealtime);
  rig.node.set_input_deadline_ms(bus::topic::kVirtualCommand, 5.0);
  rig.node.on_surface_state(surfaces(s, 0, SurfaceVector::Zero()), rig.io.now());
  rig.node.on_virtual_command(command(s, 0), rig.io.now());
  rig.io.advance_ms(50.0);
  rig.node.input_deadline_missed(bus::topic::kVirtualCommand);
  rig.node.on_surface_state(surfaces(s, 49, SurfaceVector::Constant(0.01)), rig.io.now());
  rig.node.on_virtual_command(command(s, 50), rig.io.now());
  EXPECT_EQ(rig.io.logged("fcs/virtual_command from controller back after 50.0 ms"), 1) << rig.io.all_logs();
  EXPECT_EQ(rig.io.logged("rate box of step 50 restarted from the surfaces' positions of step 49"), 1);
}

}  // namespace
}  // namespace fcs::test
