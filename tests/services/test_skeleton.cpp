// The service skeleton's own logic, in process (label `skeleton`): which peer statuses are believed,
// silence confirmed once per silence, what a liveliness change says, readiness against the expected
// peers, refusing or noting another run on the domain, the status a service publishes, and a hot
// standby's takeover raised once however the primary's loss is reported.
#include "fcs/dds/bus.hpp"
#include "fcs/node/controller.hpp"
#include "fcs/service/peer_watch.hpp"
#include "fcs/service/status.hpp"

#include "node_harness.hpp"

#include <gtest/gtest.h>

#include <map>

namespace fcs::test {
namespace {

using dds::Clock;
using dds::InstanceHandle;
using dds::SampleMeta;
using Ms = std::chrono::milliseconds;

double shipped_config_silence_ms() {
  return config::load_services_config((config_dir() / "services.yaml").string()).silence_confirm_ms;
}

InstanceHandle handle(std::uint8_t id) {
  InstanceHandle h;
  h.value[0] = id;
  h.value[15] = 1;
  return h;
}

bus::ServiceStatus status(const std::string& service, node::ServiceState state = node::ServiceState::kRunning) {
  service::StatusInputs in;
  in.service = service;
  in.state = state;
  return service::status_sample(in);
}

// A peer watch over a fake bus: writers by handle, and every rejection it reports.
struct WatchRig {
  explicit WatchRig(double confirm_ms = 100.0)
      : watch(
            "plant", [this](const InstanceHandle& h) { return writers.count(h.value[0]) ? writers[h.value[0]] : ""; },
            confirm_ms, [this](const bus::Verdict& v) { rejected.push_back(v); }) {}
  std::optional<bus::ServiceStatus> sample(const bus::ServiceStatus& s, std::uint8_t writer) {
    return watch.on_sample(s, SampleMeta{now, handle(writer)});
  }
  std::map<std::uint8_t, std::string> writers;
  std::vector<bus::Verdict> rejected;
  Clock::time_point now = Clock::time_point(std::chrono::seconds(100));
  service::PeerWatch watch;
};

TEST(PeerWatch, OnlyAServiceSpeaksForItself) {
  WatchRig r;
  r.writers = {{1, "controller"}, {2, "rogue"}, {3, "controller_standby"}};
  EXPECT_TRUE(r.sample(status("controller"), 1));
  EXPECT_FALSE(r.sample(status("controller"), 2)) << "a status for the controller from another participant";
  ASSERT_EQ(r.rejected.size(), 1u);
  EXPECT_EQ(r.rejected[0].reason, bus::Rejection::kUnexpectedWriter);
  EXPECT_NE(r.rejected[0].why.find("written by participant 'rogue'"), std::string::npos) << r.rejected[0].why;
  EXPECT_TRUE(r.sample(status("controller_standby"), 3)) << "an instance of a service speaks for itself";
  EXPECT_FALSE(r.sample(status("autopilot"), 2));
  EXPECT_EQ(r.rejected.back().reason, bus::Rejection::kOutOfRange);
  EXPECT_FALSE(r.sample(status("plant"), 4)) << "an undiscovered writer's status is held";
  EXPECT_TRUE(r.watch.retry_undiscovered().empty()) << "still undiscovered";
  r.writers[4] = "plant";
  EXPECT_TRUE(r.watch.retry_undiscovered().empty()) << "our own status, once discovered, is not a peer's";
  EXPECT_EQ(r.watch.peers().count("controller"), 1u);
}

TEST(PeerWatch, ASilenceIsConfirmedOnceAfterTheConfirmTimeAndEndsWithTheNextStatus) {
  WatchRig r(100.0);
  r.writers = {{1, "allocator"}};
  ASSERT_TRUE(r.sample(status("allocator"), 1));
  r.watch.on_liveliness(handle(1), false, r.now);
  EXPECT_EQ(r.watch.next_confirmation(), r.now + Ms(100));
  EXPECT_TRUE(r.watch.confirm_silences(r.now + Ms(99)).empty()) << "not yet";
  // Back within the confirm time (a frozen service seeing every lease lapse at once): not silent.
  r.watch.on_liveliness(handle(1), true, r.now + Ms(50));
  EXPECT_TRUE(r.watch.confirm_silences(r.now + Ms(500)).empty());
  r.watch.on_liveliness(handle(1), false, r.now + Ms(600));
  EXPECT_EQ(r.watch.confirm_silences(r.now + Ms(700)), std::vector<std::string>{"allocator"});
  // The same silence reported again (its participant's lease ending later): not a second loss.
  r.watch.on_liveliness(handle(1), false, r.now + Ms(8000));
  EXPECT_FALSE(r.watch.next_confirmation());
  EXPECT_TRUE(r.watch.confirm_silences(r.now + Ms(9000)).empty());
  // It publishes again (a restart), then goes silent again: a new silence.
  r.writers[2] = "allocator";
  ASSERT_TRUE(r.sample(status("allocator"), 2));
  r.watch.on_liveliness(handle(2), false, r.now + Ms(10000));
  EXPECT_EQ(r.watch.confirm_silences(r.now + Ms(10100)), std::vector<std::string>{"allocator"});
}

TEST(PeerWatch, APeerThatEndedIsNotSilentWhenItsLeaseLapses) {
  WatchRig r;
  r.writers = {{1, "guidance"}};
  ASSERT_TRUE(r.sample(status("guidance", node::ServiceState::kFinished), 1));
  r.watch.on_liveliness(handle(1), false, r.now);
  EXPECT_TRUE(r.watch.confirm_silences(r.now + Ms(1000)).empty());
}

TEST(Liveliness, AChangeSaysAliveLostOrNothingNew) {
  using dds::LivelinessTransition;
  EXPECT_EQ(dds::liveliness_transition(1, 0), LivelinessTransition::kAlive);   // a writer matched, alive
  EXPECT_EQ(dds::liveliness_transition(1, -1), LivelinessTransition::kAlive);  // a lost writer back
  EXPECT_EQ(dds::liveliness_transition(-1, 1), LivelinessTransition::kLost);   // its lease lapsed
  EXPECT_EQ(dds::liveliness_transition(-1, 0), LivelinessTransition::kLost);   // gone while alive
  EXPECT_EQ(dds::liveliness_transition(0, -1), LivelinessTransition::kNone);   // a lost writer removed
  EXPECT_EQ(dds::liveliness_transition(0, 0), LivelinessTransition::kNone);
}

// The primary dies once: its lease lapses, and seconds later its participant is removed. The standby
// says it takes over once (it said so twice, the second at the removal).
TEST(StandbyTakeover, RaisedOncePerLossOfThePrimary) {
  const Scenario s = load("paper-deadzone");
  FakeIo io;
  node::ControllerNode standby(std::string(bus::name::kControllerStandby), s, bus::Mode::kRealtime, shipped_settings(),
                               io);
  WatchRig r(shipped_config_silence_ms());
  r.writers = {{1, "controller"}};
  ASSERT_TRUE(r.sample(status("controller"), 1));
  // The service's wiring (common/service): liveliness through liveliness_transition, each confirmed
  // silence to the node.
  const auto liveliness = [&](int alive_change, int not_alive_change, Clock::time_point at) {
    const auto t = dds::liveliness_transition(alive_change, not_alive_change);
    if (t != dds::LivelinessTransition::kNone)
      r.watch.on_liveliness(handle(1), t == dds::LivelinessTransition::kAlive, at);
    for (const std::string& who : r.watch.confirm_silences(at)) standby.on_twin_silent(who);
  };
  liveliness(-1, 1, r.now);             // killed: the lease lapses
  liveliness(0, 0, r.now + Ms(3000));   // (the service thread's next wake-up)
  liveliness(0, -1, r.now + Ms(8000));  // its participant removed
  liveliness(0, 0, r.now + Ms(12000));
  int takeovers = 0;
  for (const auto& e : io.events) takeovers += e.id == fcs::EventId::kStandbyTakeover ? 1 : 0;
  EXPECT_EQ(takeovers, 1) << io.all_logs();
}

TEST(Readiness, AnEndpointIsMatchedOnlyByTheServicesItExpects) {
  EXPECT_EQ(dds::missing_peers({"guidance", "controller"}, {"controller", "fcs-record", "rogue"}), "guidance");
  EXPECT_EQ(dds::missing_peers({"controller"}, {"controllers"}), "controller") << "a look-alike name is not the peer";
  EXPECT_EQ(dds::missing_peers({"plant", "allocator"}, {}), "plant, allocator");
  EXPECT_EQ(dds::missing_peers({}, {"anyone"}), "");
}

dds::RemoteIdentity service_of(const std::string& run, const std::string& name, const std::string& host,
                               std::int64_t started_ms) {
  dds::RemoteIdentity r;
  r.run = run;
  r.name = name;
  r.host = host;
  r.started_ms = started_ms;
  return r;
}

TEST(RunIsolation, ALoopThatWasFirstIsLeftAloneAndNewcomersAreCountedOnce) {
  service::RunIsolation starting(42, 5000);
  const std::vector<dds::RemoteIdentity> older = {service_of("vm-1", "plant", "vm", 4000),
                                                  service_of("vm-1", "guidance", "vm", 4100)};
  const auto d = starting.on_discovery(older, false);
  ASSERT_TRUE(d.refuse);
  EXPECT_EQ(*d.refuse,
            "domain 42 already carries run vm-1 (plant on vm, guidance on vm): one loop per domain; stop it or "
            "choose another --domain");
  // A running loop only notes the newcomers of another run, each once.
  service::RunIsolation running(42, 5000);
  const std::vector<dds::RemoteIdentity> newer = {service_of("vm-2", "plant", "vm", 6000)};
  EXPECT_FALSE(running.on_discovery(older, true).refuse) << "running: never refuses";
  EXPECT_EQ(running.ignored(), 2u);
  EXPECT_TRUE(running.on_discovery(older, true).newly_seen.empty()) << "each counted once";
  EXPECT_EQ(running.on_discovery(newer, true).newly_seen.size(), 1u);
  EXPECT_EQ(running.ignored(), 3u);
  // A newer loop does not make one that is starting refuse.
  service::RunIsolation early(42, 5000);
  EXPECT_FALSE(early.on_discovery(newer, false).refuse);
}

TEST(Status, ASampleOfTheCountersAndTheLoop) {
  service::StatusInputs in;
  in.service = "allocator";
  in.state = node::ServiceState::kFailsafe;
  in.mode = bus::Mode::kRealtime;
  in.deadline_misses_requested = 3;
  in.deadline_misses_offered = 1;
  in.rejections.add(bus::Rejection::kStale);
  in.rejections.add(bus::Rejection::kStale);
  in.rejections.add(bus::Rejection::kMalformed);
  EXPECT_EQ(service::status_sample(in).loop.processing_time_mean_us, 0.0) << "no output yet";
  in.loop.output(7, 0.007, 10.0);
  in.loop.output(8, 0.008, 30.0);
  in.detail = "holding";
  const bus::ServiceStatus s = service::status_sample(in);
  EXPECT_EQ(s.service, "allocator");
  EXPECT_EQ(s.state, bus::ServiceState::SERVICE_FAILSAFE);
  EXPECT_EQ(s.mode, "realtime");
  EXPECT_EQ(s.deadline_misses_requested, 3u);
  EXPECT_EQ(s.deadline_misses_offered, 1u);
  EXPECT_EQ(s.rejected_stale, 2u);
  EXPECT_EQ(s.rejected_malformed, 1u);
  EXPECT_EQ(s.rejected_non_finite, 0u);
  EXPECT_EQ(s.loop.steps_processed, 2u);
  EXPECT_EQ(s.loop.last_step, 8);
  EXPECT_EQ(s.loop.last_sim_time_s, 0.008);
  EXPECT_EQ(s.loop.processing_time_mean_us, 20.0);
  EXPECT_EQ(s.loop.processing_time_max_us, 30.0);
  EXPECT_EQ(s.detail, "holding");
  EXPECT_FALSE(bus::check_values(s, bus::SampleLimits{3.14, 100.0, 1e4})) << "what a service publishes passes";
}

}  // namespace
}  // namespace fcs::test
