// GuidanceNode: r_k for each accepted x_k; the step discipline of its input (SPEC §9).
#include "fcs/node/guidance.hpp"

#include "node_harness.hpp"

namespace fcs::test {
namespace {

class GuidanceNodeTest : public ::testing::Test {
 protected:
  explicit GuidanceNodeTest(bus::Mode mode = bus::Mode::kLockstep)
      : scenario_(load("paper-deadzone")), node_(scenario_, mode, shipped_settings(), io_) {
    node_.publish_reference = [this](const bus::Reference& r) { published_.push_back(r); };
  }
  Scenario scenario_;
  FakeIo io_;
  node::GuidanceNode node_;
  std::vector<bus::Reference> published_;
};

TEST_F(GuidanceNodeTest, AnswersEachStateWithTheProfileAtItsTime) {
  const ReferenceProfile profile(scenario_.reference);
  for (std::int64_t k = 0; k < 8000; ++k) node_.on_state(state_sample(scenario_, k), io_.now());
  ASSERT_EQ(published_.size(), 8000u);
  for (std::int64_t k : {0, 5999, 6000, 7999}) {
    const auto& r = published_[static_cast<std::size_t>(k)];
    EXPECT_EQ(r.step, k);
    EXPECT_EQ(r.sim_time_s, step_time(k, scenario_.step_s));
    EXPECT_EQ(vec(r.r), profile.evaluate(r.sim_time_s)) << "step " << k;
  }
  // The p step at 6 s and the alpha step at 7 s: the node does not answer a constant.
  EXPECT_NE(published_.front().r, published_.back().r);
  EXPECT_EQ(io_.outputs.size(), 8000u);
  EXPECT_TRUE(io_.rejections.empty());
}

TEST_F(GuidanceNodeTest, DuplicateStaleSkippedAndMistimedStatesAreRejectedAndNotAnswered) {
  node_.on_state(state_sample(scenario_, 0), io_.now());
  node_.on_state(state_sample(scenario_, 1), io_.now());
  node_.on_state(state_sample(scenario_, 1), io_.now());  // duplicate
  node_.on_state(state_sample(scenario_, 0), io_.now());  // stale
  node_.on_state(state_sample(scenario_, 3), io_.now());  // lockstep: step 2 skipped
  bus::AircraftState wrong_time = state_sample(scenario_, 2);
  wrong_time.sim_time_s += 1e-9;
  node_.on_state(wrong_time, io_.now());
  node_.on_state(state_sample(scenario_, scenario_.steps()), io_.now());  // beyond the run
  ASSERT_EQ(io_.rejections.size(), 5u);
  EXPECT_EQ(io_.rejections[0].verdict.reason, bus::Rejection::kDuplicate);
  EXPECT_EQ(io_.rejections[1].verdict.reason, bus::Rejection::kStale);
  EXPECT_EQ(io_.rejections[2].verdict.reason, bus::Rejection::kOutOfSequence);
  EXPECT_EQ(io_.rejections[3].verdict.reason, bus::Rejection::kOutOfRange);
  EXPECT_EQ(io_.rejections[4].verdict.reason, bus::Rejection::kOutOfRange);
  EXPECT_EQ(io_.rejections[2].verdict.why, "step 3 while step 2 is expected");
  for (const auto& r : io_.rejections) EXPECT_EQ(r.topic, bus::topic::kAircraftState);
  ASSERT_EQ(published_.size(), 2u);
  // The stream goes on at the expected step.
  node_.on_state(state_sample(scenario_, 2), io_.now());
  EXPECT_EQ(published_.back().step, 2);
}

class RealtimeGuidanceNodeTest : public GuidanceNodeTest {
 protected:
  RealtimeGuidanceNodeTest() : GuidanceNodeTest(bus::Mode::kRealtime) {}
};

TEST_F(RealtimeGuidanceNodeTest, SkippedStepsAreFineAndAGapIsReportedOnceWithTheProducer) {
  node_.set_input_deadline_ms(bus::topic::kAircraftState, 5.0);
  node_.on_state(state_sample(scenario_, 0), io_.now());
  io_.advance_ms(3.0);
  node_.on_state(state_sample(scenario_, 4), io_.now());  // realtime may skip steps
  EXPECT_TRUE(io_.rejections.empty());
  io_.advance_ms(4.0);
  node_.input_deadline_missed(bus::topic::kAircraftState);  // 4 ms < deadline: a late signal, no loss
  EXPECT_FALSE(node_.input_lost(bus::topic::kAircraftState));
  io_.advance_ms(10.0);
  node_.input_deadline_missed(bus::topic::kAircraftState);
  node_.input_deadline_missed(bus::topic::kAircraftState);  // counted once
  EXPECT_TRUE(node_.input_lost(bus::topic::kAircraftState));
  EXPECT_EQ(io_.logged("fcs/aircraft_state from plant missing: 14.0 ms without a sample (deadline 5.0 ms)"), 1)
      << io_.all_logs();
  io_.advance_ms(6.0);
  node_.on_state(state_sample(scenario_, 25), io_.now());
  EXPECT_FALSE(node_.input_lost(bus::topic::kAircraftState));
  EXPECT_EQ(io_.logged("fcs/aircraft_state from plant back after 20.0 ms"), 1) << io_.all_logs();
  EXPECT_EQ(node_.input_gap_summary(), "fcs/aircraft_state 1 (longest 20.0 ms)");
  // And on fcs/event: lost at the last step taken, back at the step that returned; the topic as condition.
  ASSERT_EQ(io_.events.size(), 2u);
  EXPECT_EQ(io_.events[0].id, fcs::EventId::kInputLost);
  EXPECT_EQ(io_.events[0].severity, fcs::Severity::kWarning);
  EXPECT_EQ(io_.events[0].step, 4);
  EXPECT_EQ(io_.events[0].condition, bus::topic::kAircraftState);
  EXPECT_EQ(io_.events[0].text, "fcs/aircraft_state from plant missing: 14.0 ms without a sample (deadline 5.0 ms)");
  EXPECT_EQ(io_.events[1].id, fcs::EventId::kInputReturned);
  EXPECT_EQ(io_.events[1].step, 25);
  EXPECT_EQ(io_.events[1].condition, bus::topic::kAircraftState);
}

TEST_F(RealtimeGuidanceNodeTest, OnlyTheFirstGapsOfAnInputBecomeEvents) {
  node_.set_input_deadline_ms(bus::topic::kAircraftState, 5.0);
  const int gaps = shipped_settings().input_gap_event_limit + 3;
  std::int64_t k = 0;
  for (int g = 0; g < gaps; ++g) {
    node_.on_state(state_sample(scenario_, k++), io_.now());
    io_.advance_ms(10.0);
    node_.input_deadline_missed(bus::topic::kAircraftState);
  }
  node_.on_state(state_sample(scenario_, k), io_.now());
  // Each gap logged (within input_gap_log_limit); events for the first input_gap_event_limit only.
  EXPECT_EQ(io_.logged("fcs/aircraft_state from plant missing"), gaps) << io_.all_logs();
  EXPECT_EQ(io_.events.size(), 2u * static_cast<std::size_t>(shipped_settings().input_gap_event_limit));
  EXPECT_EQ(node_.input_gap_summary(), "fcs/aircraft_state " + std::to_string(gaps) + " (longest 10.0 ms)");
}

}  // namespace
}  // namespace fcs::test
