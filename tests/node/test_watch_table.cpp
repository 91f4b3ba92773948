// The fdir watch table: persistence, the action's cooldown, staleness, clearing; the watchable fields
// are the IDL's (as fcs_dictionary.json lists them) and read the sample's values; and FdirNode with a
// table: a lockstep step waits for its aircraft_state, a reconfigure action isolates the surface in
// the diagnosis (active) or only reports (passive).
#include "fcs/bus/bus_table.hpp"
#include "fcs/components.hpp"
#include "fcs/config/idl_fields.hpp"
#include "fcs/node/allocator.hpp"
#include "fcs/node/fdir.hpp"
#include "fcs/node/fields.hpp"
#include "fcs/node/watch.hpp"

#include "node_harness.hpp"

namespace fcs::test {
namespace {

FdirWatch make_watch(const char* name, const char* topic, const char* field, WatchComparison comparison, double limit,
                     int persistence, double stale_age_ms = 0.0) {
  FdirWatch w;
  w.name = name;
  w.topic = topic;
  w.field = field;
  w.field_index = node::watchable_field_index(w.topic, w.field);
  w.unit = "rad";
  w.comparison = comparison;
  w.limit = limit;
  w.persistence_steps = persistence;
  w.stale_age_ms = stale_age_ms;
  return w;
}

FdirWatch alpha_watch(int persistence, double stale_age_ms = 0.0) {
  return make_watch("alpha_high", bus::topic::kAircraftState, "x[0]", WatchComparison::kGreater, 0.2, persistence,
                    stale_age_ms);
}

FdirAction event_action(double cooldown_ms) {
  FdirAction a;
  a.name = "warn";
  a.cooldown_ms = cooldown_ms;
  return a;
}

struct TableRun {
  node::WatchTable table;
  bus::AircraftState x;
  // Step k with alpha = `alpha` (a sample of step k), or no aircraft_state at all.
  std::vector<node::WatchOutcome> step(std::int64_t k, std::optional<double> alpha, double state_age_steps = 0) {
    node::WatchedStep s;
    if (alpha) {
      x.step = k;
      x.sim_time_s = step_time(k, 0.001) - state_age_steps * 0.001;
      x.x[0] = *alpha;
      s.aircraft_state = &x;
    }
    return table.step(k, step_time(k, 0.001), s);
  }
};

std::vector<node::WatchOutcome::Kind> kinds(const std::vector<node::WatchOutcome>& o) {
  std::vector<node::WatchOutcome::Kind> k;
  for (const auto& x : o) k.push_back(x.kind);
  return k;
}

TEST(WatchTable, FiresOnceAfterPersistenceAndClearsWhenItPasses) {
  TableRun r{node::WatchTable({alpha_watch(3)}, {event_action(0)}, 0.001), {}};
  EXPECT_TRUE(r.step(0, 0.3).empty());
  EXPECT_TRUE(r.step(1, 0.3).empty());
  const auto fired = r.step(2, 0.25);
  ASSERT_EQ(kinds(fired), std::vector{node::WatchOutcome::kFired});
  EXPECT_EQ(fired[0].value, 0.25);
  EXPECT_EQ(r.table.describe(fired[0]),
            "watch alpha_high: fcs/aircraft_state x[0] = 0.25 rad (14.32 deg) > 0.2 rad (11.46 deg) for 3 steps");
  EXPECT_TRUE(r.step(3, 0.3).empty());  // still failing: fired once per episode
  EXPECT_EQ(kinds(r.step(4, 0.1)), std::vector{node::WatchOutcome::kCleared});
  EXPECT_TRUE(r.step(5, 0.1).empty());
  // A broken run of failures does not add up.
  r.step(6, 0.3);
  r.step(7, 0.3);
  EXPECT_TRUE(r.step(8, 0.1).empty());
  EXPECT_TRUE(r.step(9, 0.3).empty());
}

TEST(WatchTable, TheActionsCooldownHoldsASecondFiringUntilItEnds) {
  TableRun r{node::WatchTable({alpha_watch(1)}, {event_action(5.0)}, 0.001), {}};
  EXPECT_EQ(kinds(r.step(0, 0.3)), std::vector{node::WatchOutcome::kFired});
  EXPECT_EQ(kinds(r.step(1, 0.1)), std::vector{node::WatchOutcome::kCleared});
  EXPECT_EQ(kinds(r.step(2, 0.3)), std::vector{node::WatchOutcome::kSuppressed});  // 2 ms after: cooling down
  EXPECT_TRUE(r.step(3, 0.3).empty());
  EXPECT_TRUE(r.step(4, 0.3).empty());
  EXPECT_EQ(kinds(r.step(5, 0.3)), std::vector{node::WatchOutcome::kFired});  // 5 ms after the first
}

TEST(WatchTable, AMissingOrOldSampleIsStaleNeitherFailingNorPassing) {
  TableRun r{node::WatchTable({alpha_watch(2, 2.0)}, {event_action(0)}, 0.001), {}};
  EXPECT_EQ(kinds(r.step(0, std::nullopt)), std::vector{node::WatchOutcome::kStale});
  EXPECT_TRUE(r.step(1, std::nullopt).empty());                                  // reported once
  EXPECT_TRUE(r.step(2, 0.3, 2).empty());                                        // 2 ms old: fresh enough, failing 1
  EXPECT_EQ(kinds(r.step(3, 0.3, 3)), std::vector{node::WatchOutcome::kStale});  // 3 ms old: stale, count reset
  EXPECT_TRUE(r.step(4, 0.3).empty());                                           // failing 1 again
  EXPECT_EQ(kinds(r.step(5, 0.3)), std::vector{node::WatchOutcome::kFired});
}

TEST(WatchTable, ComparisonsAreStrictOrInclusiveAsNamed) {
  EXPECT_TRUE(comparison_fails(WatchComparison::kGreater, 1.1, 1.0));
  EXPECT_FALSE(comparison_fails(WatchComparison::kGreater, 1.0, 1.0));
  EXPECT_TRUE(comparison_fails(WatchComparison::kGreaterEqual, 1.0, 1.0));
  EXPECT_TRUE(comparison_fails(WatchComparison::kLess, 0.9, 1.0));
  EXPECT_FALSE(comparison_fails(WatchComparison::kLess, 1.0, 1.0));
  EXPECT_TRUE(comparison_fails(WatchComparison::kLessEqual, 1.0, 1.0));
  EXPECT_TRUE(comparison_fails(WatchComparison::kAbsGreater, -1.5, 1.0));
  EXPECT_FALSE(comparison_fails(WatchComparison::kAbsGreater, -0.5, 1.0));
  for (const char* n : {"gt", "ge", "lt", "le", "abs_gt"})
    EXPECT_EQ(comparison_name(*comparison_from_name(n)), std::string(n));
  EXPECT_FALSE(comparison_from_name("gte"));
}

// Every watchable field is a leaf of the topic's IDL type, in the IDL's order; only the adapter's
// publish_time_ns is left out.
TEST(WatchableFields, AreTheIdlLeavesOfEachWatchableTopic) {
  for (std::string_view t : node::watchable_topics()) {
    std::vector<std::string> idl;
    for (const config::IdlField& f : config::idl_fields(bus::topic_info(t).type))
      if (f.path != "publish_time_ns") idl.push_back(f.path);
    EXPECT_EQ(node::watchable_fields(t), idl) << t;
  }
  EXPECT_TRUE(node::watchable_fields(bus::topic::kSurfaceHealth).empty());
  EXPECT_EQ(node::watchable_field_index(bus::topic::kAircraftState, "publish_time_ns"), -1);
}

TEST(WatchableFields, ReadTheValuesTheSampleHolds) {
  bus::AircraftState x;
  x.step = 42;
  x.sim_time_s = 0.042;
  x.x = {0.1, 0.2, 0.3, 0.4, 0.5};
  bus::SurfaceState g;
  g.step = 42;
  g.gamma = {1, 2, 3, 4, 5};
  g.failsafe = true;
  g.position_fixed[3] = true;
  g.u = {-1, -2, -3, -4, -5};
  bus::SurfaceDiagnosis d;
  d.condition[2] = static_cast<std::uint32_t>(SurfaceCondition::kFloating);
  d.residual_rad[4] = 0.125;
  const node::WatchedStep s{&x, &g, &d};
  const auto value = [&](const char* topic, const char* field) {
    const int i = node::watchable_field_index(topic, field);
    EXPECT_GE(i, 0) << field;
    return node::watched_value(s, topic, i);
  };
  EXPECT_EQ(value(bus::topic::kAircraftState, "step"), 42.0);
  EXPECT_EQ(value(bus::topic::kAircraftState, "x[3]"), 0.4);
  EXPECT_EQ(value(bus::topic::kSurfaceState, "gamma[1]"), 2.0);
  EXPECT_EQ(value(bus::topic::kSurfaceState, "failsafe"), 1.0);
  EXPECT_EQ(value(bus::topic::kSurfaceState, "position_fixed[3]"), 1.0);
  EXPECT_EQ(value(bus::topic::kSurfaceState, "position_fixed[2]"), 0.0);
  EXPECT_EQ(value(bus::topic::kSurfaceState, "u[4]"), -5.0);
  EXPECT_EQ(value(bus::topic::kSurfaceDiagnosis, "condition[2]"), static_cast<double>(SurfaceCondition::kFloating));
  EXPECT_EQ(value(bus::topic::kSurfaceDiagnosis, "residual_rad[4]"), 0.125);
}

// A scenario with the limit-watches preset, its table replaced by `watches` and `actions`.
Scenario with_table(std::vector<FdirWatch> watches, std::vector<FdirAction> actions, FdirMode mode) {
  Scenario s = load("fault-stuck-left-elevon-wls-detected");
  s.fdir.mode = mode;
  s.fdir.watches = std::move(watches);
  s.fdir.actions = std::move(actions);
  return s;
}

bus::SurfaceState surface_state(std::int64_t k, double gamma0) {
  SurfaceVector gamma = SurfaceVector::Zero();
  gamma[0] = gamma0;
  return node::surface_state_sample(k, step_time(k, 0.001), gamma, false, node::Lineage{});
}

// Surface i's diagnosis in a published sample.
SurfaceDiagnosis surface(const bus::SurfaceDiagnosis& d, std::size_t i) { return node::diagnoses_of(d)[i]; }

TEST(FdirNodeWatches, LockstepWaitsForTheStepsAircraftStateAndRaisesTheEvent) {
  const Scenario s = with_table({alpha_watch(2)}, {event_action(0)}, FdirMode::kActive);
  FakeIo io;
  node::FdirNode n(s, bus::Mode::kLockstep, shipped_settings(), io);
  ASSERT_TRUE(n.reads_aircraft_state());
  std::vector<bus::SurfaceDiagnosis> out;
  n.publish_diagnosis = [&](const bus::SurfaceDiagnosis& d) { out.push_back(d); };
  for (std::int64_t k = 0; k < 3; ++k) {
    n.on_surface_state(surface_state(k, 0.0), io.now());  // before its aircraft_state: waits
    EXPECT_EQ(out.size(), static_cast<std::size_t>(k));
    bus::AircraftState x = node::state_sample(k, step_time(k, 0.001), StateVector::Zero());
    x.x[0] = 0.3;
    n.on_aircraft_state(x, io.now());
    EXPECT_EQ(out.size(), static_cast<std::size_t>(k + 1));
  }
  ASSERT_EQ(io.events.size(), 1u);
  EXPECT_EQ(io.events[0].id, fcs::EventId::kWatchFired);
  EXPECT_EQ(io.events[0].severity, fcs::Severity::kWarning);
  EXPECT_EQ(io.events[0].step, 1);
  EXPECT_NE(io.events[0].text.find("watch alpha_high: fcs/aircraft_state x[0] = 0.3 rad"), std::string::npos)
      << io.events[0].text;
}

// Realtime: the step is judged with the newest aircraft_state at once (no waiting); one older than
// the stale age, or none, makes the watch stale, reported once per episode.
TEST(FdirNodeWatches, RealtimeJudgesWithTheNewestAircraftStateAndReportsItStale) {
  const Scenario s = with_table({alpha_watch(1, 2.0)}, {event_action(0)}, FdirMode::kActive);
  FakeIo io;
  node::FdirNode n(s, bus::Mode::kRealtime, shipped_settings(), io);
  std::vector<bus::SurfaceDiagnosis> out;
  n.publish_diagnosis = [&](const bus::SurfaceDiagnosis& d) { out.push_back(d); };
  n.on_surface_state(surface_state(0, 0.0), io.now());  // no aircraft_state yet
  n.on_surface_state(surface_state(1, 0.0), io.now());
  ASSERT_EQ(out.size(), 2u);
  ASSERT_EQ(io.events.size(), 1u);
  EXPECT_EQ(io.events[0].id, fcs::EventId::kWatchStale);
  bus::AircraftState x = node::state_sample(2, step_time(2, 0.001), StateVector::Zero());
  x.x[0] = 0.3;
  n.on_aircraft_state(x, io.now());
  n.on_surface_state(surface_state(4, 0.0), io.now());  // 2 ms newer: fresh enough, and failing
  ASSERT_EQ(io.events.size(), 2u);
  EXPECT_EQ(io.events[1].id, fcs::EventId::kWatchFired);
  n.on_surface_state(surface_state(5, 0.0), io.now());  // 3 ms newer: stale again
  ASSERT_EQ(io.events.size(), 3u);
  EXPECT_EQ(io.events[2].id, fcs::EventId::kWatchStale);
  EXPECT_EQ(out.size(), 4u);
}

FdirWatch residual_watch() {
  return make_watch("left_elevon_trip", bus::topic::kSurfaceState, "gamma[0]", WatchComparison::kAbsGreater, 0.1, 1);
}

FdirAction isolate_left_elevon() {
  FdirAction a;
  a.name = "isolate";
  a.type = FdirActionType::kReconfigure;
  a.severity = fcs::Severity::kError;
  a.surface = 0;
  a.condition = SurfaceCondition::kFloating;
  return a;
}

TEST(FdirNodeWatches, AReconfigureActionIsolatesTheSurfaceInTheDiagnosisWhenActive) {
  for (const FdirMode mode : {FdirMode::kActive, FdirMode::kPassive}) {
    const Scenario s = with_table({residual_watch()}, {isolate_left_elevon()}, mode);
    FakeIo io;
    node::FdirNode n(s, bus::Mode::kLockstep, shipped_settings(), io);
    EXPECT_FALSE(n.reads_aircraft_state());
    std::vector<bus::SurfaceDiagnosis> out;
    n.publish_diagnosis = [&](const bus::SurfaceDiagnosis& d) { out.push_back(d); };
    n.on_surface_state(surface_state(0, 0.0), io.now());
    n.on_surface_state(surface_state(1, 0.2), io.now());  // the table fires at step 1
    n.on_surface_state(surface_state(2, 0.0), io.now());  // and the isolation stays
    ASSERT_EQ(out.size(), 3u);
    ASSERT_FALSE(io.events.empty());
    const node::EventRecord& e = io.events[0];
    // Active: the isolation is the surface's detection; passive: only the firing is reported.
    EXPECT_EQ(e.id, mode == FdirMode::kActive ? fcs::EventId::kFaultDetected : fcs::EventId::kWatchFired);
    EXPECT_EQ(e.surface, 0);
    EXPECT_EQ(e.condition, "floating");
    EXPECT_EQ(surface(out[0], 0).condition, SurfaceCondition::kHealthy);
    if (mode == FdirMode::kActive) {
      for (std::size_t k : {1u, 2u}) {
        EXPECT_EQ(surface(out[k], 0).condition, SurfaceCondition::kFloating) << k;
        EXPECT_EQ(surface(out[k], 0).effectiveness, 0.0);
        EXPECT_EQ(surface(out[k], 0).detected_step, 1);
      }
      ASSERT_EQ(n.detections().size(), 1u);
      EXPECT_EQ(n.detections()[0].condition, "floating");
      EXPECT_EQ(allocation_health(surface(out[2], 0), s.actuator.slope).effectiveness, 0.0);
    } else {
      EXPECT_NE(e.text.find("(passive: not applied)"), std::string::npos) << e.text;
      EXPECT_EQ(surface(out[2], 0).condition, SurfaceCondition::kHealthy);
      EXPECT_TRUE(n.detections().empty());
    }
  }
}

// A park action holds the surface at its fail-safe position in the allocator's view; a switch_allocator
// action names itself in the diagnosis and the allocator switches preset from the next step, once.
TEST(FdirNodeWatches, ParkAndSwitchAllocatorReachTheAllocatorThroughTheDiagnosis) {
  FdirAction park = isolate_left_elevon();
  park.name = "park";
  park.type = FdirActionType::kPark;
  FdirAction to_ft = event_action(0);
  to_ft.name = "to_fault_tolerant";
  to_ft.type = FdirActionType::kSwitchAllocator;
  to_ft.allocator = config::load_allocator(std::string(FCS_SOURCE_DIR) + "/config/allocators/wls_fault_tolerant.yaml");
  to_ft.allocator->name = "wls_fault_tolerant";
  FdirWatch second = residual_watch();
  second.name = "left_elevon_switch";
  second.action = 1;
  const Scenario s = with_table({residual_watch(), second}, {park, to_ft}, FdirMode::kActive);
  FakeIo io;
  node::FdirNode n(s, bus::Mode::kLockstep, shipped_settings(), io);
  std::vector<bus::SurfaceDiagnosis> out;
  n.publish_diagnosis = [&](const bus::SurfaceDiagnosis& d) { out.push_back(d); };
  n.on_surface_state(surface_state(0, 0.0), io.now());
  n.on_surface_state(surface_state(1, 0.2), io.now());
  ASSERT_EQ(out.size(), 2u);
  EXPECT_FALSE(surface(out[0], 0).parked);
  EXPECT_EQ(out[0].allocator_action, -1);
  EXPECT_TRUE(surface(out[1], 0).parked);
  EXPECT_EQ(surface(out[1], 0).stuck_position_rad, s.aircraft.limits[0].failsafe_position_rad);
  EXPECT_EQ(out[1].allocator_action, 1);
  ASSERT_EQ(io.events.size(), 2u);
  EXPECT_NE(io.events[0].text.find("parks left_elevon at its fail-safe position 0.00 deg"), std::string::npos)
      << io.events[0].text;
  EXPECT_NE(io.events[1].text.find("switches the allocator to wls_fault_tolerant"), std::string::npos)
      << io.events[1].text;
  const SurfaceAllocationHealth h = allocation_health(surface(out[1], 0), s.actuator.slope);
  EXPECT_TRUE(h.position_fixed);
  EXPECT_EQ(h.fixed_position_rad, s.aircraft.limits[0].failsafe_position_rad / s.actuator.slope);

  node::AllocatorNode allocator(s, bus::Mode::kLockstep, shipped_settings(), io);
  allocator.take_diagnosis(out[0]);
  EXPECT_EQ(io.events.size(), 2u);
  allocator.take_diagnosis(out[1]);
  allocator.take_diagnosis(out[1]);  // the same action in force: no second switch
  ASSERT_EQ(io.events.size(), 3u);
  EXPECT_EQ(io.events[2].id, fcs::EventId::kAllocatorSwitched);
  EXPECT_EQ(
      io.events[2].text,
      "allocator switched from wls to wls_fault_tolerant from step 2 on (fdir action to_fault_tolerant at step 1)");
  // An index that is not a switch_allocator action of the preset is refused, counted and logged.
  bus::SurfaceDiagnosis bad = out[1];
  bad.step = 2;
  bad.allocator_action = 0;
  allocator.take_diagnosis(bad);
  ASSERT_EQ(io.rejections.size(), 1u);
  EXPECT_EQ(io.rejections[0].verdict.why,
            "allocator_action 0 at step 2 is not a switch_allocator action of fdir preset default");
  EXPECT_EQ(io.events.size(), 3u);
}

TEST(FdirNodeWatches, TheShippedTableLoadsAndReadsAircraftState) {
  Scenario s = load("fault-stuck-left-elevon-wls-detected");
  s.fdir = config::load_fdir(std::string(FCS_SOURCE_DIR) + "/config/fdir/limit-watches.yaml");
  EXPECT_EQ(s.fdir.watches.size(), 8u);
  EXPECT_EQ(s.fdir.actions.size(), 7u);
  EXPECT_EQ(s.fdir.actions[6].allocator->name, "wls_fault_tolerant");
  EXPECT_NEAR(s.fdir.watches[0].limit, 12.0 * kRadPerDeg, 1e-15);
  EXPECT_EQ(s.fdir.watches[1].unit, "rad/s");
  EXPECT_EQ(s.fdir.actions[s.fdir.watches[6].action].surface, 4);
  EXPECT_TRUE(node::run_shape(s, false).fdir_reads_aircraft_state);
}

}  // namespace
}  // namespace fcs::test
