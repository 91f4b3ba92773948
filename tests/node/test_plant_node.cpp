// PlantNode, the run's conductor: the start gate, lockstep steps and the stall diagnosis that names
// the service holding up the chain, realtime ticks on the (fake) clock, losing and taking back a
// service, the end-of-run answers and the report.
#include "fcs/loop/closed_loop.hpp"
#include "fcs/node/plant.hpp"

#include "node_harness.hpp"

namespace fcs::test {
namespace {

// A timeout as the plant's messages write it (%g).
std::string seconds(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

node::PeerStatus peer(node::ServiceState st, std::int64_t last_step = -1, const std::string& detail = "") {
  node::PeerStatus p;
  p.state = st;
  p.last_step = last_step;
  p.detail = detail;
  p.final_report = "final";
  return p;
}

const std::vector<std::string> kOthers = {"guidance", "controller", "allocator", "actuator_bank"};

class PlantNodeTest : public ::testing::Test {
 protected:
  explicit PlantNodeTest(bus::Mode mode = bus::Mode::kLockstep, bool standby = false)
      : scenario_(short_run(load("paper-deadzone"))), node_(scenario_, mode, settings(standby), io_) {
    io_.set_state(node::ServiceState::kStarting, "");
    node_.publish_state = [this](const bus::AircraftState& x) { published_.push_back(x); };
    node_.write_row = [this](const TraceRow& r) { rows_.push_back(r); };
    node_.write_report = [this](const node::RunReport& r) { report_ = r; };
    node_.describe_unmatched = [] { return std::string("reader fcs/surface_state: waiting for actuator_bank"); };
  }
  static Scenario short_run(Scenario s) {
    s.duration_s = 0.05;  // 50 steps
    return s;
  }
  static node::NodeSettings settings(bool standby) {
    node::NodeSettings n = shipped_settings();
    n.standby_controller = standby;
    return n;
  }
  void all_ready() {
    node_.on_ready();
    for (const auto& who : kOthers) node_.on_peer_status(who, peer(node::ServiceState::kReady));
  }
  bus::SurfaceState answer(std::int64_t k, const SurfaceVector& gamma = SurfaceVector::Constant(0.01)) {
    node::Lineage lineage;
    lineage.u = gamma * 2.0;
    return node::surface_state_sample(k, step_time(k, scenario_.step_s), gamma, false, lineage);
  }
  void finish_answers() {
    for (const auto& who : kOthers) node_.on_peer_status(who, peer(node::ServiceState::kFinished, 49));
  }

  Scenario scenario_;
  FakeIo io_;
  node::PlantNode node_;
  std::vector<bus::AircraftState> published_;
  std::vector<TraceRow> rows_;
  std::optional<node::RunReport> report_;
};

TEST_F(PlantNodeTest, StartsStepZeroOnlyOnceAllFiveAreReady) {
  node_.on_ready();
  for (std::size_t i = 0; i + 1 < kOthers.size(); ++i)
    node_.on_peer_status(kOthers[i], peer(node::ServiceState::kReady));
  EXPECT_TRUE(published_.empty()) << "actuator_bank is not READY yet";
  node_.on_peer_status("actuator_bank", peer(node::ServiceState::kReady));
  ASSERT_EQ(published_.size(), 1u);
  EXPECT_EQ(published_[0].step, 0);
  EXPECT_EQ(vec(published_[0].x), scenario_.initial_state);
  EXPECT_EQ(io_.state(), node::ServiceState::kRunning);
}

TEST_F(PlantNodeTest, NamesTheServicesNotReadyWhenTheStartGateTimesOut) {
  node_.on_ready();
  node_.on_peer_status("guidance", peer(node::ServiceState::kReady));
  node_.on_peer_status("allocator", peer(node::ServiceState::kStarting));
  ASSERT_TRUE(node_.next_wakeup());
  io_.advance_ms(shipped_settings().match_timeout_s * 1e3);
  node_.on_wakeup(*node_.next_wakeup());
  ASSERT_TRUE(io_.finished);
  EXPECT_EQ(io_.finished->code, node::exit_code::kStalled);
  EXPECT_EQ(io_.finished->detail, "services not READY after " + seconds(shipped_settings().match_timeout_s) +
                                      " s: controller (not seen), allocator (STARTING), actuator_bank (not seen)");
}

TEST_F(PlantNodeTest, BeforeItsOwnEndpointsMatchTheTimeoutNamesTheUnmatchedEndpoints) {
  node_.on_wakeup(*node_.next_wakeup());
  ASSERT_TRUE(io_.finished);
  EXPECT_EQ(io_.finished->detail, "services not READY after " + seconds(shipped_settings().match_timeout_s) +
                                      " s: reader fcs/surface_state: waiting for actuator_bank");
}

TEST_F(PlantNodeTest, LockstepRunsEveryStepOnItsAnswerAndEndsWithTheReport) {
  all_ready();
  Plant reference(scenario_.aircraft, scenario_.initial_state);
  for (std::int64_t k = 0; k < 50; ++k) {
    ASSERT_EQ(published_.back().step, k);
    ASSERT_EQ(vec(published_.back().x), reference.state());
    node_.on_surface_state(answer(k), io_.now());
    reference.step(SurfaceVector::Constant(0.01), step_time(k, scenario_.step_s), scenario_.step_s);
  }
  ASSERT_EQ(rows_.size(), 50u);
  EXPECT_EQ(rows_[7].u, SurfaceVector::Constant(0.02)) << "u comes from surface_state's lineage";
  EXPECT_EQ(io_.state(), node::ServiceState::kFinished) << "the announcement";
  EXPECT_FALSE(io_.finished) << "waiting for the answers";
  finish_answers();
  ASSERT_TRUE(report_);
  EXPECT_EQ(report_->metrics.steps, 50);
  EXPECT_EQ(report_->peer_reports.size(), 4u);
  ASSERT_TRUE(io_.finished);
  EXPECT_EQ(io_.finished->code, node::exit_code::kOk);
  EXPECT_EQ(io_.finished->detail, "run complete: 50 steps");
}

TEST_F(PlantNodeTest, AnAnswerForAStateNotYetPublishedIsRejected) {
  all_ready();
  node_.on_surface_state(answer(1), io_.now());
  ASSERT_EQ(io_.rejections.size(), 1u);
  EXPECT_EQ(io_.rejections[0].verdict.why, "step 1 ahead of the latest aircraft state (step 0)");
  EXPECT_TRUE(rows_.empty());
}

TEST_F(PlantNodeTest, LockstepStallNamesTheFirstServiceBehindInTheChain) {
  all_ready();
  for (std::int64_t k = 0; k < 3; ++k) node_.on_surface_state(answer(k), io_.now());
  // Step 3: guidance answered it (its status says so), the controller did not.
  node_.on_peer_status("guidance", peer(node::ServiceState::kRunning, 3));
  node_.on_peer_status("controller", peer(node::ServiceState::kRunning, 2));
  node_.on_peer_status("allocator", peer(node::ServiceState::kRunning, 2));
  node_.on_peer_status("actuator_bank", peer(node::ServiceState::kRunning, 2));
  io_.advance_ms(shipped_settings().lockstep_step_timeout_ms - 1.0);
  EXPECT_GT(*node_.next_wakeup(), io_.now()) << "the step timeout is lockstep_step_timeout_ms";
  io_.advance_ms(1.0);
  node_.on_wakeup(io_.now());
  ASSERT_TRUE(io_.finished);
  EXPECT_EQ(io_.finished->code, node::exit_code::kStalled);
  EXPECT_EQ(io_.finished->detail, "lockstep stalled at step 3: waited " +
                                      seconds(shipped_settings().lockstep_step_timeout_ms) +
                                      " ms for fcs/virtual_command (from controller), "
                                      "fcs/surface_command (from allocator), fcs/surface_state (from actuator_bank)");
}

TEST_F(PlantNodeTest, LockstepEndsWhenAServiceFailsOrGoesSilent) {
  all_ready();
  node_.on_surface_state(answer(0), io_.now());
  node_.on_peer_status("allocator", peer(node::ServiceState::kFailed, 0, "boom"));
  ASSERT_TRUE(io_.finished);
  EXPECT_EQ(io_.finished->code, node::exit_code::kPeerFailed);
  EXPECT_EQ(io_.finished->detail, "allocator is FAILED at step 1: boom");
}

TEST_F(PlantNodeTest, ASilentServiceInLockstepIsNamedWithWhatTheStepWaitsFor) {
  all_ready();
  node_.on_peer_silent("controller");
  ASSERT_TRUE(io_.finished);
  EXPECT_EQ(io_.finished->detail,
            "controller went silent (service_status liveliness lost) at step 0, which was waiting for "
            "fcs/reference (from guidance), fcs/virtual_command (from controller), fcs/surface_command (from "
            "allocator), fcs/surface_state (from actuator_bank)");
}

TEST_F(PlantNodeTest, NoFinishedAnswerWithinTheTimeoutNamesWhoDidNotAnswer) {
  all_ready();
  for (std::int64_t k = 0; k < 50; ++k) node_.on_surface_state(answer(k), io_.now());
  node_.on_peer_status("guidance", peer(node::ServiceState::kFinished, 49));
  io_.advance_ms(shipped_settings().finish_timeout_ms);
  node_.on_wakeup(*node_.next_wakeup());
  ASSERT_TRUE(io_.finished);
  EXPECT_EQ(io_.finished->code, node::exit_code::kPeerFailed);
  EXPECT_EQ(io_.finished->detail, "run complete, but no FINISHED answer within " +
                                      seconds(shipped_settings().finish_timeout_ms) +
                                      " ms from controller, allocator, actuator_bank");
  EXPECT_TRUE(report_) << "metrics are written all the same";
}

class RealtimePlantNodeTest : public PlantNodeTest {
 protected:
  RealtimePlantNodeTest() : PlantNodeTest(bus::Mode::kRealtime) {}
};

TEST_F(RealtimePlantNodeTest, TicksOnTheClockWithTheLatestSurfaceState) {
  all_ready();
  const node::TimePoint start = io_.now();
  EXPECT_EQ(*node_.next_wakeup(), node::after_ms(start, 1.0));
  // Step 0's answer arrives 0.4 ms later; step 1's never does.
  io_.advance_ms(0.4);
  node_.on_surface_state(answer(0, SurfaceVector::Constant(0.03)), io_.now());
  EXPECT_TRUE(rows_.empty()) << "realtime waits for the tick";
  io_.advance_ms(0.6);
  node_.on_wakeup(io_.now());
  io_.advance_ms(1.2);  // 0.2 ms late
  node_.on_wakeup(io_.now());
  ASSERT_EQ(rows_.size(), 2u);
  EXPECT_EQ(rows_[0].gamma, SurfaceVector::Constant(0.03));
  EXPECT_EQ(rows_[1].gamma, SurfaceVector::Constant(0.03)) << "no answer for step 1: the latest gamma";
  EXPECT_EQ(published_.size(), 3u);
  for (std::int64_t k = 2; k < 50; ++k) {
    io_.advance_ms(1.0);
    node_.on_wakeup(io_.now());
  }
  finish_answers();
  ASSERT_TRUE(report_);
  EXPECT_EQ(report_->extra.at("loop_latency_samples"), 1.0);
  EXPECT_NEAR(report_->extra.at("loop_latency_us.p50"), 400.0, 1e-6);
  EXPECT_EQ(report_->extra.at("realtime_steps_without_surface_state"), 49.0);
  EXPECT_NEAR(report_->extra.at("tick_jitter_us.max"), 200.0, 1e-6);
  EXPECT_EQ(io_.finished->code, node::exit_code::kOk);
}

// Run-long figures in fixed memory: each latency goes out as it is measured (loop_latency.csv); a
// surface state of a step older than latency_window_steps is flown, counted, but has no latency.
TEST(RealtimePlantNode, LatenciesStreamOutAndAStepOlderThanTheWindowIsCountedUnmeasured) {
  Scenario s = load("paper-deadzone");
  s.duration_s = 0.05;
  node::NodeSettings settings = shipped_settings();
  settings.latency_window_steps = 4;
  FakeIo io;
  io.set_state(node::ServiceState::kStarting, "");
  node::PlantNode plant(s, bus::Mode::kRealtime, settings, io);
  std::vector<std::pair<std::int64_t, double>> streamed;
  std::optional<node::RunReport> report;
  plant.publish_state = [](const bus::AircraftState&) {};
  plant.write_row = [](const TraceRow&) {};
  plant.write_report = [&](const node::RunReport& r) { report = r; };
  plant.write_latency = [&](std::int64_t k, double us) { streamed.emplace_back(k, us); };
  plant.on_ready();
  for (const auto& who : kOthers) plant.on_peer_status(who, peer(node::ServiceState::kReady));
  const auto answer = [&](std::int64_t k) {
    plant.on_surface_state(node::surface_state_sample(k, step_time(k, s.step_s), SurfaceVector::Zero(), false, {}),
                           io.now());
  };
  for (std::int64_t k = 1; k <= 6; ++k) {
    io.advance_ms(1.0);
    plant.on_wakeup(io.now());
  }
  io.advance_ms(0.25);
  answer(1);  // published 6 steps ago: beyond the window of 4
  answer(5);  // 1.25 ms after its publication
  for (std::int64_t k = 7; k <= 50; ++k) {
    io.advance_ms(1.0);
    plant.on_wakeup(io.now());
  }
  for (const auto& who : kOthers) plant.on_peer_status(who, peer(node::ServiceState::kFinished, 49));
  ASSERT_TRUE(report);
  ASSERT_EQ(streamed.size(), 1u);
  EXPECT_EQ(streamed[0].first, 5);
  EXPECT_NEAR(streamed[0].second, 1250.0, 1e-6);
  EXPECT_EQ(report->extra.at("loop_latency_samples"), 1.0);
  EXPECT_EQ(report->extra.at("loop_latency_unmeasured"), 1.0);
  EXPECT_EQ(report->extra.at("realtime_steps_without_surface_state"), 48.0) << "both answers were flown";
  EXPECT_NEAR(report->extra.at("loop_latency_us.p50"), 1250.0, 1e-6);
}

TEST_F(RealtimePlantNodeTest, FliesOnWithoutALostServiceAndTakesItBack) {
  all_ready();
  io_.advance_ms(1.0);
  node_.on_wakeup(io_.now());
  node_.on_peer_status("allocator", peer(node::ServiceState::kFailed, 0, "killed"));
  EXPECT_FALSE(io_.finished);
  EXPECT_EQ(io_.states.back().detail, "running realtime without allocator (since step 1)");
  node_.on_peer_status("allocator", peer(node::ServiceState::kRunning, 5));
  EXPECT_EQ(io_.states.back().detail, "running realtime");
  EXPECT_EQ(io_.logged("plant: allocator is back (RUNNING) at step 1"), 1);
  for (std::int64_t k = 1; k < 50; ++k) {
    io_.advance_ms(1.0);
    node_.on_wakeup(io_.now());
  }
  finish_answers();
  ASSERT_TRUE(io_.finished);
  EXPECT_EQ(io_.finished->code, node::exit_code::kOk);
}

TEST_F(RealtimePlantNodeTest, AServiceLostAndNotBackFailsTheRunAfterItsReport) {
  all_ready();
  node_.on_peer_silent("guidance");
  for (std::int64_t k = 0; k < 50; ++k) {
    io_.advance_ms(1.0);
    node_.on_wakeup(io_.now());
  }
  for (const auto& who : {"controller", "allocator", "actuator_bank"}) {
    node_.on_peer_status(who, peer(node::ServiceState::kFinished, 49));
  }
  ASSERT_TRUE(report_);
  ASSERT_TRUE(io_.finished);
  EXPECT_EQ(io_.finished->code, node::exit_code::kPeerFailed);
  EXPECT_EQ(io_.finished->detail, "run complete, but lost and not back: guidance (since step 0)");
}

class StandbyPlantNodeTest : public PlantNodeTest {
 protected:
  StandbyPlantNodeTest() : PlantNodeTest(bus::Mode::kRealtime, true) {}
};

TEST_F(StandbyPlantNodeTest, WaitsForTheStandbyAndSurvivesLosingThePrimaryController) {
  all_ready();
  EXPECT_TRUE(published_.empty()) << "the hot standby must be READY before step 0";
  node_.on_peer_status("controller_standby", peer(node::ServiceState::kReady));
  ASSERT_EQ(published_.size(), 1u);
  node_.on_peer_silent("controller");
  EXPECT_EQ(io_.logged("the other controller instance carries fcs/virtual_command (hot standby)"), 1);
  for (std::int64_t k = 0; k < 50; ++k) {
    io_.advance_ms(1.0);
    node_.on_wakeup(io_.now());
  }
  for (const auto& who : {"guidance", "allocator", "actuator_bank", "controller_standby"}) {
    node_.on_peer_status(who, peer(node::ServiceState::kFinished, 49));
  }
  ASSERT_TRUE(io_.finished);
  EXPECT_EQ(io_.finished->code, node::exit_code::kOk) << io_.finished->detail;
}

}  // namespace
}  // namespace fcs::test
