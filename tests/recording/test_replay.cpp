// fcs-replay's rules (tools/recording/replay.hpp): which topics it replays and which services it
// stands in for, given the live ones; publication-order reordering; the replay clock; decoding steps and
// senders; and the step-by-step comparison of live outputs with recorded ones.
#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <string>
#include <vector>

#include "fcs/idl/fcsPubSubTypes.h"
#include "fcs/recording/replay.hpp"
#include "fcs/recording/topics.hpp"

namespace {

using fcs::dds::Mode;
using fcs::recording::find_topic;
using fcs::recording::TopicInfo;

std::vector<const TopicInfo*> all_topics() {
  std::vector<const TopicInfo*> v;
  for (const auto& t : fcs::recording::topics()) v.push_back(&t);
  return v;
}

std::vector<std::string> names(const std::vector<const TopicInfo*>& v) {
  std::vector<std::string> n;
  for (const auto* t : v) n.push_back(t->name);
  return n;
}

const fcs::recording::StandIn* stand_in(const fcs::recording::ReplayPlan& p, const std::string& name) {
  for (const auto& s : p.stand_ins)
    if (s.participant == name) return &s;
  return nullptr;
}

template <class PubSub, class T>
std::vector<std::uint8_t> serialize(T sample) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

std::vector<std::uint8_t> surface_command(std::int64_t step, double u0) {
  fcs::msg::SurfaceCommand c;
  c.step(step);
  c.sim_time_s(static_cast<double>(step) * 1e-3);
  c.u()[0] = u0;
  return serialize<fcs::msg::SurfaceCommandPubSubType>(c);
}

TEST(ReplayPlan, StandsInForEveryServiceButTheLiveAllocator) {
  const auto plan = fcs::recording::plan_replay({"allocator"}, all_topics(), {}, Mode::kLockstep);
  // Everything but what the live allocator publishes and the services' answers to parameter requests.
  EXPECT_EQ(names(plan.replayed),
            (std::vector<std::string>{"fcs/aircraft_state", "fcs/reference", "fcs/virtual_command", "fcs/surface_state",
                                      "fcs/surface_diagnosis", "fcs/surface_health", "fcs/fault_command",
                                      "fcs/service_status", "fcs/event", "fcs/parameter_request"}));
  EXPECT_EQ(names(plan.live_outputs), std::vector<std::string>{"fcs/surface_command"});
  EXPECT_TRUE(plan.warnings.empty());
  EXPECT_EQ(stand_in(plan, "allocator"), nullptr);

  // The controller's stand-in publishes v (the allocator waits for it from "controller").
  const auto* controller = stand_in(plan, "controller");
  ASSERT_NE(controller, nullptr);
  EXPECT_EQ(names(controller->writes), (std::vector<std::string>{"fcs/virtual_command", "fcs/service_status"}));
  EXPECT_TRUE(controller->reads.empty());
  // The allocator's surface_command writer waits for the actuator_bank: its stand-in reads it. The
  // plant reads surface_state only (r, v, u come as its lineage), so its stand-in reads nothing of
  // the allocator's.
  const auto* bank = stand_in(plan, "actuator_bank");
  ASSERT_NE(bank, nullptr);
  EXPECT_EQ(names(bank->writes),
            (std::vector<std::string>{"fcs/surface_state", "fcs/surface_health", "fcs/service_status"}));
  EXPECT_EQ(names(bank->reads), std::vector<std::string>{"fcs/surface_command"});
  const auto* plant = stand_in(plan, "plant");
  ASSERT_NE(plant, nullptr);
  EXPECT_TRUE(plant->reads.empty());
  EXPECT_EQ(names(plant->writes), (std::vector<std::string>{"fcs/aircraft_state", "fcs/service_status"}));
  // A recording of a run with FDIR: fdir's stand-in publishes the diagnosis.
  const auto* fdir = stand_in(plan, "fdir");
  ASSERT_NE(fdir, nullptr);
  EXPECT_EQ(names(fdir->writes), (std::vector<std::string>{"fcs/surface_diagnosis", "fcs/service_status"}));
  // Fault commands (from fcs-fault), events and statuses of other senders go out as fcs-replay.
  const auto* other = stand_in(plan, fcs::recording::kReplayParticipant);
  ASSERT_NE(other, nullptr);
  EXPECT_EQ(names(other->writes), (std::vector<std::string>{"fcs/fault_command", "fcs/service_status", "fcs/event",
                                                            "fcs/parameter_request"}));
}

TEST(ReplayPlan, WithoutLiveServicesEverythingIsReplayedAndNothingRead) {
  const auto plan = fcs::recording::plan_replay({}, all_topics(), {}, Mode::kRealtime);
  // Every topic but the services' answers to parameter requests (the replayed requests make them anew).
  EXPECT_EQ(plan.replayed.size(), fcs::recording::topics().size() - 2);
  EXPECT_TRUE(plan.live_outputs.empty());
  for (const auto& s : plan.stand_ins) EXPECT_TRUE(s.reads.empty()) << s.participant;
  ASSERT_NE(stand_in(plan, "plant"), nullptr);
  EXPECT_EQ(names(stand_in(plan, "plant")->writes),
            (std::vector<std::string>{"fcs/aircraft_state", "fcs/service_status"}));
}

TEST(ReplayPlan, RefusesTopicsItCannotReplayAndNamesThem) {
  const std::vector<const TopicInfo*> sc{find_topic("fcs/surface_command")};
  try {
    fcs::recording::plan_replay({"allocator"}, all_topics(), sc, Mode::kLockstep);
    FAIL() << "replaying the live allocator's topic was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "fcs/surface_command is published by the live allocator, it cannot be replayed too");
  }
  const std::vector<const TopicInfo*> only_v{find_topic("fcs/virtual_command")};
  try {
    fcs::recording::plan_replay({}, only_v, {find_topic("fcs/reference")}, Mode::kLockstep);
    FAIL() << "a topic missing from the recording was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "fcs/reference is not in the recording");
  }
  EXPECT_THROW(fcs::recording::parse_service_list("allocator,autopilot"), std::invalid_argument);
  EXPECT_EQ(fcs::recording::parse_service_list("actuator-bank, plant"),
            (std::vector<std::string>{"actuator_bank", "plant"}));
}

TEST(ReplayPlan, WarnsAboutALiveServiceInputThatNothingPublishes) {
  // Realtime: the allocator reads surface_state in every run (lockstep only reconfiguring from the truth).
  const std::vector<const TopicInfo*> only_v{find_topic("fcs/virtual_command")};
  EXPECT_TRUE(fcs::recording::plan_replay({"allocator"}, all_topics(), only_v, Mode::kLockstep).warnings.empty());
  const auto plan = fcs::recording::plan_replay({"allocator"}, all_topics(), only_v, Mode::kRealtime);
  EXPECT_EQ(names(plan.replayed), std::vector<std::string>{"fcs/virtual_command"});
  ASSERT_EQ(plan.warnings.size(), 1u);
  EXPECT_EQ(plan.warnings[0],
            "the live allocator reads fcs/surface_state, which is neither replayed nor published "
            "by a live service: it will wait for it");
}

TEST(ReorderBuffer, ReleasesInLogTimeOrderOnceTheWindowHasPassed) {
  const TopicInfo* t = find_topic("fcs/reference");
  fcs::recording::ReorderBuffer b(100);
  std::uint64_t order = 0;
  // fcs-record's take order: a topic's samples, then another's with earlier publish times.
  for (std::uint64_t ns : {10u, 20u, 30u, 5u, 15u, 25u}) b.push({ns, order++, t, {}});
  EXPECT_FALSE(b.pop(false).has_value()) << "nothing is 100 ns older than the newest yet";
  b.push({120, order++, t, {}});
  auto m = b.pop(false);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->time_ns, 5u);
  m = b.pop(false);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->time_ns, 10u);
  m = b.pop(false);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->time_ns, 15u);
  m = b.pop(false);
  ASSERT_TRUE(m) << "20 is exactly the window older than 120";
  EXPECT_EQ(m->time_ns, 20u);
  EXPECT_FALSE(b.pop(false).has_value()) << "25 is less than the window older than 120";
}

TEST(ReorderBuffer, FlushEmptiesInOrderAndTiesKeepFileOrder) {
  const TopicInfo* t = find_topic("fcs/reference");
  fcs::recording::ReorderBuffer b(1'000'000);
  b.push({7, 0, t, {1}});
  b.push({7, 1, t, {2}});
  b.push({3, 2, t, {3}});
  std::vector<int> out;
  while (auto m = b.pop(true)) out.push_back(m->bytes[0]);
  EXPECT_EQ(out, (std::vector<int>{3, 1, 2}));
  EXPECT_EQ(b.size(), 0u);
}

TEST(ReplayClock, KeepsTheRecordedSpacingDividedByTheRate) {
  fcs::recording::ReplayClock c(2.0);
  EXPECT_DOUBLE_EQ(c.due_s(5'000'000'000), 0.0);
  EXPECT_DOUBLE_EQ(c.due_s(6'000'000'000), 0.5);
  EXPECT_DOUBLE_EQ(c.due_s(9'000'000'000), 2.0);
  EXPECT_DOUBLE_EQ(c.due_s(4'000'000'000), 0.0) << "older than the first: at once";
}

TEST(ReplayDecoding, StepsAndSendersOfRealPayloads) {
  const auto bytes = surface_command(4321, 0.1);
  const auto step = fcs::recording::loop_step(*find_topic("fcs/surface_command"), bytes.data(), bytes.size());
  ASSERT_TRUE(step);
  EXPECT_EQ(*step, 4321);
  const std::vector<std::uint8_t> garbage{0, 1, 0, 0, 9};
  EXPECT_FALSE(fcs::recording::loop_step(*find_topic("fcs/surface_command"), garbage.data(), garbage.size()));
  EXPECT_FALSE(fcs::recording::loop_step(*find_topic("fcs/fault_command"), bytes.data(), bytes.size()))
      << "fault_command has no step";

  fcs::msg::ServiceStatus s;
  s.service("allocator");
  s.state(fcs::msg::SERVICE_RUNNING);
  const auto status = serialize<fcs::msg::ServiceStatusPubSubType>(s);
  EXPECT_EQ(fcs::recording::status_sender(status.data(), status.size()), "allocator");
  EXPECT_EQ(fcs::recording::status_sender(garbage.data(), garbage.size()), "");
}

TEST(OutputComparison, CountsEqualDifferingMissingAndUnexpectedOutputs) {
  const TopicInfo& sc = *find_topic("fcs/surface_command");
  fcs::recording::OutputComparison c;
  for (std::int64_t k = 0; k < 6; ++k) c.expect(sc, k, surface_command(k, 0.01 * static_cast<double>(k)));
  // The replayed inputs covered steps 1..4: the outputs of 0 and 5 are not expected.
  for (std::int64_t k = 1; k <= 4; ++k) c.replayed_step(k);
  EXPECT_FALSE(c.complete());
  c.received(sc, 1, surface_command(1, 0.01));
  c.received(sc, 2, surface_command(2, 0.02 + 1e-15));  // one ulp-scale change is a difference
  c.received(sc, 3, surface_command(3, 0.03));
  EXPECT_FALSE(c.complete()) << "step 4 is still missing";
  c.received(sc, 3, surface_command(3, 0.03));  // repeated
  c.received(sc, 9, surface_command(9, 0.0));   // a step the recording has no output of
  const auto r = c.results();
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].topic, "fcs/surface_command");
  EXPECT_EQ(r[0].expected, 4u);
  EXPECT_EQ(r[0].received, 4u);
  EXPECT_EQ(r[0].equal, 2u);
  EXPECT_EQ(r[0].differ, 1u);
  EXPECT_EQ(r[0].first_difference_step, 2);
  EXPECT_EQ(r[0].missing, 1u);
  EXPECT_EQ(r[0].unexpected, 1u);
  EXPECT_EQ(r[0].repeated, 1u);
  EXPECT_FALSE(r[0].ok());

  fcs::recording::OutputComparison good;
  for (std::int64_t k = 0; k < 3; ++k) {
    good.expect(sc, k, surface_command(k, 0.5));
    good.replayed_step(k);
    good.received(sc, k, surface_command(k, 0.5));
  }
  EXPECT_TRUE(good.complete());
  EXPECT_TRUE(good.results()[0].ok());
  EXPECT_EQ(good.results()[0].equal, 3u);
}

}  // namespace
