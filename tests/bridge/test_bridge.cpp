// fcs_bridge without sockets or DDS: the bounded queues, the protocol's frames, the core's channels,
// subscriptions, late joiners, slow clients, sim time, client fault commands and parameter requests,
// the JSON fault command and parameter request checks (fcs-fault's and fcs-param's), the config loader
// and the static files.
#include "fcs/bridge/config.hpp"
#include "fcs/bridge/core.hpp"
#include "fcs/bridge/fault_json.hpp"
#include "fcs/bridge/parameter_json.hpp"
#include "fcs/bridge/protocol.hpp"
#include "fcs/bridge/queues.hpp"
#include "fcs/bridge/samples.hpp"
#include "fcs/bridge/static_files.hpp"
#include "fcs/config/loader.hpp"
#include "fcs/config/parameters.hpp"
#include "fcs/dds/topics.hpp"
#include "fcs/dds/types.hpp"
#include "fcs/fault_args.hpp"
#include "fcs/idl/fcsPubSubTypes.h"
#include "fcs/idl_text.hpp"
#include "fcs/node/parameters.hpp"
#include "fcs/node/samples.hpp"
#include "fcs/recording/topics.hpp"

#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

namespace fcs::bridge {
namespace {

using nlohmann::json;
namespace topic = dds::topic;
using namespace std::chrono_literals;

template <class PubSub, class T>
std::vector<std::uint8_t> encode(const T& sample) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(const_cast<T*>(&sample), &payload));
  return {payload.data, payload.data + payload.length};
}

// A plain sample as fastddsgen's type.
template <class T>
typename dds::DdsType<T>::Msg msg_of(const T& plain) {
  typename dds::DdsType<T>::Msg m;
  dds::to_dds(plain, m);
  return m;
}

msg::Reference reference(std::int64_t step, double t_s, const AxisVector& r) {
  bus::Reference plain;
  plain.step = step;
  plain.sim_time_s = t_s;
  plain.r = to_array<kAxes>(r);
  return msg_of(plain);
}

BusSample sample_of(const char* topic_name, std::vector<std::uint8_t> bytes, std::string run = "") {
  const auto* t = recording::find_topic(topic_name);
  EXPECT_NE(t, nullptr);
  return BusSample{t, std::move(bytes), std::move(run)};
}

BusSample aircraft_state(std::int64_t step) {
  StateVector x;
  x << 0.01 * static_cast<double>(step), -0.02, 0.3, 0.004, -0.5;
  bus::AircraftState a = node::state_sample(step, static_cast<double>(step) * 1e-3, x);
  a.publish_time_ns = 123456789;
  return sample_of(topic::kAircraftState, encode<msg::AircraftStatePubSubType>(msg_of(a)));
}

BusSample service_status(const std::string& service, msg::ServiceState state, std::string run = "") {
  msg::ServiceStatus s;
  s.service(service);
  s.state(state);
  s.mode("lockstep");
  return sample_of(topic::kServiceStatus, encode<msg::ServiceStatusPubSubType>(s), std::move(run));
}

BusSample surface_health(const std::string& surface, double t_s, std::uint64_t last_command_id = 0,
                         bool refused = false, const std::string& detail = "") {
  msg::SurfaceHealth h;
  h.surface(surface);
  h.sim_time_s(t_s);
  h.step(static_cast<std::int64_t>(t_s * 1000));
  h.effectiveness(1.0);
  h.last_command_id(last_command_id);
  h.last_command_refused(refused);
  h.detail(detail);
  return sample_of(topic::kSurfaceHealth, encode<msg::SurfaceHealthPubSubType>(h));
}

BusSample event(const std::string& surface, std::int64_t step) {
  msg::Event e;
  e.serial(1);
  e.id(msg::EVENT_FAULT_DETECTED);
  e.source("fdir");
  e.step(step);
  e.sim_time_s(static_cast<double>(step) * 1e-3);
  e.surface(surface);
  return sample_of(topic::kEvent, encode<msg::EventPubSubType>(e));
}

std::uint32_t u32_at(const std::string& s, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = v << 8 | static_cast<std::uint8_t>(s[at + static_cast<std::size_t>(i)]);
  return v;
}
std::uint64_t u64_at(const std::string& s, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = v << 8 | static_cast<std::uint8_t>(s[at + static_cast<std::size_t>(i)]);
  return v;
}

std::vector<Frame> drain(BridgeCore& core, ClientId id) {
  std::vector<Frame> out;
  auto* q = core.outbox(id);
  while (q != nullptr && !q->empty()) {
    out.push_back(q->front());
    q->pop();
  }
  return out;
}

std::vector<json> statuses(const std::vector<Frame>& frames) {
  std::vector<json> out;
  for (const auto& f : frames) {
    if (f.binary) continue;
    json j = json::parse(f.data);
    if (j["op"] == "status") out.push_back(j);
  }
  return out;
}

// The message data frames of a drain: (subscription id, time ns, payload).
struct Data {
  std::uint32_t subscription;
  std::uint64_t time_ns;
  std::vector<std::uint8_t> payload;
};
std::vector<Data> messages(const std::vector<Frame>& frames) {
  std::vector<Data> out;
  for (const auto& f : frames) {
    if (!f.binary || f.data[0] != opcode::kMessageData) continue;
    out.push_back({u32_at(f.data, 1), u64_at(f.data, 5), {f.data.begin() + 13, f.data.end()}});
  }
  return out;
}

std::uint32_t channel_id(const BridgeCore& core, const char* name) {
  for (const auto& c : core.channels())
    if (c.topic == name) return c.id;
  ADD_FAILURE() << "no channel " << name;
  return 0;
}

std::string subscribe_json(std::uint32_t sub, std::uint32_t channel) {
  return json{{"op", "subscribe"}, {"subscriptions", {{{"id", sub}, {"channelId", channel}}}}}.dump();
}

// A client's advertise of (id, topic, encoding) channels.
struct ClientChannel {
  int id;
  const char* topic;
  const char* encoding;
};
std::string advertise_json_of(const std::vector<ClientChannel>& channels) {
  json list = json::array();
  for (const auto& c : channels) {
    list.push_back(
        {{"id", c.id}, {"topic", c.topic}, {"encoding", c.encoding}, {"schemaName", "fcs::msg::FaultCommand"}});
  }
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string client_message(std::uint32_t channel, const std::string& payload) {
  std::string m(5, '\0');
  m[0] = static_cast<char>(opcode::kClientMessageData);
  for (int i = 0; i < 4; ++i) m[1 + static_cast<std::size_t>(i)] = static_cast<char>((channel >> (8 * i)) & 0xFF);
  return m + payload;
}

BusSample parameter_ack(std::uint64_t request_id, bus::ParameterOutcome outcome, std::int64_t step,
                        const std::string& reason) {
  bus::ParameterAck a;
  a.request_id = request_id;
  a.service = "controller";
  a.key = "controller.k1";
  a.outcome = outcome;
  a.step = step;
  a.sim_time_s = static_cast<double>(step) * 1e-3;
  a.reason = reason;
  return sample_of(topic::kParameterAck, encode<msg::ParameterAckPubSubType>(msg_of(a)));
}

CoreOptions options(bool allow_faults = false) {
  CoreOptions o;
  o.config = load_bridge_config(FCS_SOURCE_DIR "/config/bridge.yaml");
  o.config.client_queue_max_messages = 100;
  o.config.client_queue_max_bytes = 1 << 20;
  o.config.time_period_ms = 50;
  o.config.drop_status_period_ms = 1000;
  o.allow_fault_commands = allow_faults;
  for (auto& l : o.limits) l = SurfaceLimits{-30 * kRadPerDeg, 30 * kRadPerDeg, 1.0, 0.0};
  std::uint64_t next = 1000;
  o.command_ids = [next]() mutable { return next += 100; };
  return o;
}

// ---- queues ----

TEST(DropOldestQueue, DropsTheOldestBeyondEitherBoundAndCountsThem) {
  DropOldestQueue<int> q(3, 100);
  for (int i = 0; i < 5; ++i) q.push(i, 10);
  EXPECT_EQ(q.size(), 3u);
  EXPECT_EQ(q.dropped(), 2u);
  EXPECT_EQ(q.front(), 2);
  EXPECT_EQ(q.push(9, 85), 2u);  // 10 + 10 + 85 > 100: two more go, oldest first
  EXPECT_EQ(q.size(), 2u);
  EXPECT_EQ(q.front(), 4);
  EXPECT_EQ(q.bytes(), 95u);
  EXPECT_EQ(q.push(10, 500), 2u);  // larger than the byte bound on its own: kept alone
  EXPECT_EQ(q.size(), 1u);
  EXPECT_EQ(q.front(), 10);
  EXPECT_EQ(q.dropped(), 6u);
}

TEST(DropOldestQueue, KeptEntriesGoOnlyWhenNothingElseCan) {
  DropOldestQueue<int> q(3, 1000);
  q.push(1, 10, true);
  q.push(2, 10);
  q.push(3, 10, true);
  q.push(4, 10);  // full: 2, the oldest without keep, goes
  q.push(5, 10);  // then 4
  std::vector<int> left;
  for (; !q.empty(); q.pop()) left.push_back(q.front());
  EXPECT_EQ(left, (std::vector<int>{1, 3, 5}));
  EXPECT_EQ(q.dropped(), 2u);
  for (int i = 0; i < 5; ++i) q.push(10 + i, 10, true);  // only kept entries: the oldest go
  for (left.clear(); !q.empty(); q.pop()) left.push_back(q.front());
  EXPECT_EQ(left, (std::vector<int>{12, 13, 14}));
  EXPECT_EQ(q.bytes(), 0u);
}

TEST(SharedDropOldestQueue, ProducersNeverWaitForTheConsumer) {
  SharedDropOldestQueue<int> q(1000);
  std::vector<std::thread> producers;
  for (int p = 0; p < 4; ++p) {
    producers.emplace_back([&q, p] {
      for (int i = 0; i < 10000; ++i) q.push(p * 10000 + i);
    });
  }
  for (auto& t : producers) t.join();  // nobody took anything: they finished anyway
  std::uint64_t dropped = 0;
  const auto taken = q.take_all(dropped);
  EXPECT_EQ(taken.size(), 1000u);
  EXPECT_EQ(dropped, 39000u);
  EXPECT_EQ(q.take_all(dropped).size(), 0u);
  EXPECT_EQ(dropped, 0u);  // reported once
  EXPECT_EQ(q.dropped(), 39000u);
}

TEST(SharedDropOldestQueue, KeepsOrderAndTheNewest) {
  SharedDropOldestQueue<int> q(3);
  for (int i = 0; i < 5; ++i) q.push(i);
  std::uint64_t dropped = 0;
  const auto taken = q.take_all(dropped);
  EXPECT_EQ(std::vector<int>(taken.begin(), taken.end()), (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(dropped, 2u);
}

// ---- protocol ----

TEST(Protocol, AcceptsBothV1SubprotocolsInTheClientsOrder) {
  EXPECT_EQ(choose_subprotocol({"foxglove.websocket.v1"}), "foxglove.websocket.v1");
  EXPECT_EQ(choose_subprotocol({"foxglove.sdk.v1"}), "foxglove.sdk.v1");
  EXPECT_EQ(choose_subprotocol({"x", "foxglove.websocket.v1", "foxglove.sdk.v1"}), "foxglove.websocket.v1");
  EXPECT_EQ(choose_subprotocol({"foxglove.sdk.v1.1", "foxglove.websocket.v2"}), "");
  EXPECT_EQ(choose_subprotocol({}), "");
}

TEST(Protocol, BinaryFramesAreLittleEndian) {
  const std::uint8_t payload[] = {0, 1, 0, 0, 42};
  const std::string f = message_data_frame(0x01020304, 0x1122334455667788ull, payload, sizeof payload);
  ASSERT_EQ(f.size(), 13u + sizeof payload);
  EXPECT_EQ(f[0], 0x01);
  EXPECT_EQ(static_cast<std::uint8_t>(f[1]), 0x04);
  EXPECT_EQ(u32_at(f, 1), 0x01020304u);
  EXPECT_EQ(u64_at(f, 5), 0x1122334455667788ull);
  EXPECT_EQ(std::memcmp(f.data() + 13, payload, sizeof payload), 0);
  const std::string t = time_frame(5'000'000'000ull);
  ASSERT_EQ(t.size(), 9u);
  EXPECT_EQ(t[0], 0x02);
  EXPECT_EQ(u64_at(t, 1), 5'000'000'000ull);
}

// ---- core: channels, subscriptions, samples ----

TEST(BridgeCore, AdvertisesEveryTopicAsTheRecordingsDo) {
  BridgeCore core(options());
  const ClientId id = core.connect("test", Clock::now());
  const auto frames = drain(core, id);
  ASSERT_GE(frames.size(), 2u);
  const json info = json::parse(frames[0].data);
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["capabilities"], json::array({"time"}));  // no clientPublish by default
  EXPECT_FALSE(info.contains("supportedEncodings"));
  EXPECT_EQ(info["metadata"]["fcs.fault_commands"], "off");
  const auto shipped = load_bridge_config(FCS_SOURCE_DIR "/config/bridge.yaml").dashboard;
  EXPECT_EQ(info["metadata"]["dashboard.redraw_rate_hz"], dashboard_metadata(shipped).at("dashboard.redraw_rate_hz"));
  EXPECT_EQ(std::stod(info["metadata"]["dashboard.history_s"].get<std::string>()), shipped.history_s);
  EXPECT_EQ(info["metadata"]["dashboard.events_shown"], std::to_string(shipped.events_shown));
  const json adv = json::parse(frames[1].data);
  EXPECT_EQ(adv["op"], "advertise");
  ASSERT_EQ(adv["channels"].size(), recording::topics().size());
  std::set<std::string> topics;
  for (const auto& c : adv["channels"]) {
    const auto* t = recording::find_topic(c["topic"].get<std::string>());
    ASSERT_NE(t, nullptr) << c["topic"];
    topics.insert(t->name);
    EXPECT_EQ(c["encoding"], "cdr");
    EXPECT_EQ(c["schemaEncoding"], "omgidl");
    EXPECT_EQ(c["schemaName"], t->type_name);
    EXPECT_EQ(c["schema"], std::string(idl::fcs_idl_text()));
  }
  EXPECT_EQ(topics.size(), recording::topics().size());  // each topic once
}

TEST(BridgeCore, ForwardsThePayloadUnchangedStampedWithSimTime) {
  BridgeCore core(options());
  const ClientId id = core.connect("test", Clock::now());
  drain(core, id);
  core.on_text(id, subscribe_json(7, channel_id(core, topic::kAircraftState)));
  const BusSample s = aircraft_state(1234);
  core.on_sample(s);
  core.on_sample(service_status("plant", msg::SERVICE_RUNNING));  // not subscribed: not sent
  const auto m = messages(drain(core, id));
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].subscription, 7u);
  EXPECT_EQ(m[0].time_ns, 1'234'000'000ull);
  EXPECT_EQ(m[0].payload, s.bytes);
  EXPECT_EQ(core.sim_time_ns(), 1'234'000'000ull);
}

TEST(BridgeCore, RefusesBadSubscriptionsWithAStatus) {
  BridgeCore core(options());
  const ClientId id = core.connect("test", Clock::now());
  drain(core, id);
  core.on_text(id, subscribe_json(1, 99));
  core.on_text(id, subscribe_json(1, 1));
  core.on_text(id, subscribe_json(1, 2));  // id 1 in use
  core.on_text(id, subscribe_json(2, 1));  // channel 1 already subscribed
  core.on_text(id, "not json");
  core.on_text(id, R"({"op": "getParameters", "parameterNames": []})");
  const auto s = statuses(drain(core, id));
  ASSERT_EQ(s.size(), 5u);
  EXPECT_NE(s[0]["message"].get<std::string>().find("no channel 99"), std::string::npos);
  EXPECT_NE(s[1]["message"].get<std::string>().find("subscription id 1 is in use"), std::string::npos);
  EXPECT_NE(s[2]["message"].get<std::string>().find("already subscribed"), std::string::npos);
  EXPECT_EQ(s[3]["level"], 2);
  EXPECT_NE(s[4]["message"].get<std::string>().find("'getParameters' is not supported"), std::string::npos);
  // Unsubscribed: nothing more arrives.
  core.on_text(id, R"({"op": "unsubscribe", "subscriptionIds": [1]})");
  core.on_sample(aircraft_state(1));
  EXPECT_TRUE(messages(drain(core, id)).empty());
}

TEST(BridgeCore, LateJoinersGetTheLatestStatusAndHealthAtOnce) {
  BridgeCore core(options());
  core.on_sample(service_status("plant", msg::SERVICE_READY));
  core.on_sample(service_status("plant", msg::SERVICE_RUNNING));
  core.on_sample(service_status("guidance", msg::SERVICE_RUNNING));
  core.on_sample(surface_health("left_elevon", 0.5));
  core.on_sample(surface_health("left_elevon", 1.5));
  const BusSample latest_right = surface_health("right_amt", 2.0);
  core.on_sample(latest_right);
  const ClientId id = core.connect("late", Clock::now());
  drain(core, id);
  core.on_text(id, subscribe_json(1, channel_id(core, topic::kServiceStatus)));
  core.on_text(id, subscribe_json(2, channel_id(core, topic::kSurfaceHealth)));
  const auto m = messages(drain(core, id));
  ASSERT_EQ(m.size(), 4u);  // one per key: guidance, plant; left_elevon, right_amt
  EXPECT_EQ(m[0].subscription, 1u);
  EXPECT_EQ(m[1].subscription, 1u);
  EXPECT_EQ(m[1].payload, service_status("plant", msg::SERVICE_RUNNING).bytes);  // the latest of plant
  EXPECT_EQ(m[2].subscription, 2u);
  EXPECT_EQ(m[2].time_ns, 1'500'000'000ull);
  EXPECT_EQ(m[3].payload, latest_right.bytes);
}

TEST(BridgeCore, ALateJoinerGetsTheServicesOfTheRunsOnTheBusNotOfEndedOnes) {
  BridgeCore core(options());
  const ClientId watching = core.connect("watching", Clock::now());
  drain(core, watching);
  // Run A had fcs-fdir and ended; run B (plain) starts.
  for (const char* s : {"plant", "guidance", "controller", "allocator", "actuator_bank", "fdir"})
    core.on_sample(service_status(s, msg::SERVICE_FINISHED, "A"));
  core.on_sample(service_status("plant", msg::SERVICE_STARTING, "B"));
  for (const char* s : {"guidance", "controller", "allocator", "actuator_bank"})
    core.on_sample(service_status(s, msg::SERVICE_READY, "B"));
  const auto told = statuses(drain(core, watching));
  ASSERT_EQ(told.size(), 1u);
  EXPECT_EQ(told[0]["id"], "fcs-bridge.run");
  EXPECT_EQ(told[0]["message"], "fcs-bridge: run B on the bus; the ended run(s) A forgotten");
  // A late sample of the forgotten run A brings neither A back nor B's statuses down.
  core.on_sample(service_status("fdir", msg::SERVICE_FINISHED, "A"));
  EXPECT_TRUE(statuses(drain(core, watching)).empty());
  EXPECT_EQ(core.late_of_forgotten_runs(), 1u);

  const ClientId late = core.connect("late", Clock::now());
  drain(core, late);
  core.on_text(late, subscribe_json(1, channel_id(core, topic::kServiceStatus)));
  const auto m = messages(drain(core, late));
  ASSERT_EQ(m.size(), 5u);  // run B's five, not run A's fdir
  for (const auto& d : m) EXPECT_NE(d.payload, service_status("fdir", msg::SERVICE_FINISHED, "A").bytes);

  // A run still going on when another starts (two loops on one domain) is kept.
  core.on_sample(service_status("plant", msg::SERVICE_RUNNING, "C"));
  const ClientId later = core.connect("later", Clock::now());
  drain(core, later);
  core.on_text(later, subscribe_json(1, channel_id(core, topic::kServiceStatus)));
  EXPECT_EQ(messages(drain(core, later)).size(), 6u);  // B's five and C's plant
}

TEST(BridgeCore, ASlowClientLosesItsOldestMessagesAndIsToldTheOthersLoseNothing) {
  BridgeCore core(options());
  const auto t0 = Clock::now();
  const ClientId slow = core.connect("slow", t0);
  const ClientId fast = core.connect("fast", t0);
  const std::uint32_t ch = channel_id(core, topic::kAircraftState);
  core.on_text(slow, subscribe_json(1, ch));
  core.on_text(fast, subscribe_json(1, ch));
  core.on_text(slow, subscribe_json(2, channel_id(core, topic::kSurfaceHealth)));
  const BusSample health = surface_health("pitch_flap", 0.0);
  core.on_text(slow, subscribe_json(3, channel_id(core, topic::kEvent)));
  core.on_sample(health);  // a keyed-topic sample: the slow client loses loop samples before it
  const BusSample detected = event("left_elevon", 1009);
  core.on_sample(detected);  // and an event: rare, and each one is news
  drain(core, fast);
  std::vector<Data> fast_got;
  for (int k = 0; k < 1000; ++k) {
    core.on_sample(aircraft_state(k));
    if (k % 10 == 9) {
      for (auto& d : messages(drain(core, fast))) fast_got.push_back(d);
    }
  }
  EXPECT_EQ(fast_got.size(), 1000u);
  EXPECT_EQ(core.outbox(slow)->size(), 100u);  // client_queue_max_messages
  core.tick(t0 + 500ms);                       // within drop_status_period_ms: not yet told
  EXPECT_TRUE(statuses(drain(core, fast)).empty());
  core.tick(t0 + 1100ms);
  const auto frames = drain(core, slow);
  const auto m = messages(frames);
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.back().time_ns, 999'000'000ull);  // the newest are kept
  EXPECT_EQ(m.front().subscription, 2u);        // and the health sample, though older
  EXPECT_EQ(m.front().payload, health.bytes);
  ASSERT_GE(m.size(), 2u);
  EXPECT_EQ(m[1].subscription, 3u);
  EXPECT_EQ(m[1].payload, detected.bytes);
  EXPECT_EQ(json::parse(frames[0].data)["op"], "serverInfo");  // as the protocol's own messages
  const auto s = statuses(frames);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0]["level"], 1);
  EXPECT_EQ(s[0]["id"], "fcs-bridge.dropped");
  EXPECT_NE(s[0]["message"].get<std::string>().find("reads too slowly: dropped its"), std::string::npos) << s[0];
  EXPECT_EQ(core.stats(slow)->dropped, core.outbox(slow)->dropped());
  EXPECT_GT(core.stats(slow)->dropped, 900u);
  EXPECT_EQ(core.stats(fast)->dropped, 0u);
}

TEST(BridgeCore, TellsEveryClientWhenTheBusQueueDropped) {
  BridgeCore core(options());
  const auto t0 = Clock::now();
  const ClientId id = core.connect("c", t0);
  drain(core, id);
  core.on_bus_dropped(17);
  core.tick(t0 + 2s);
  const auto s = statuses(drain(core, id));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NE(s[0]["message"].get<std::string>().find("dropped 17 samples"), std::string::npos) << s[0];
}

TEST(BridgeCore, TellsEveryClientOfLoopStepsThatNeverReachedItAndOfItsStalls) {
  BridgeCore core(options());
  const auto t0 = Clock::now();
  const ClientId id = core.connect("c", t0);
  drain(core, id);
  const auto from = [](BusSample s, std::uint64_t writer) {
    s.writer = writer;
    return s;
  };
  for (std::int64_t k : {10, 11, 12, 20, 21}) core.on_sample(from(aircraft_state(k), 7));  // 13..19 lost
  core.on_sample(from(aircraft_state(5000), 8));  // another writer (a restarted plant): its own sequence
  core.on_sample(from(aircraft_state(5001), 8));
  core.on_sample(from(aircraft_state(15), 7));  // older: not a gap
  EXPECT_EQ(core.missing_steps().at(topic::kAircraftState), 7u);
  core.tick(t0 + 1500ms);
  auto s = statuses(drain(core, id));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0]["id"], "fcs-bridge.bus-missing");
  EXPECT_EQ(s[0]["message"],
            "fcs-bridge: 7 loop samples never reached the bridge (steps missing, in all: fcs/aircraft_state 7)");
  core.on_stall(612.4);
  s = statuses(drain(core, id));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0]["id"], "fcs-bridge.stall");
  EXPECT_EQ(s[0]["message"],
            "fcs-bridge: the bridge got no CPU for 612 ms: what the bus sent meanwhile may be lost (steps missing are "
            "reported)");
  EXPECT_EQ(core.stalls(), 1u);
}

TEST(BridgeCore, SendsSimTimeAtMostEveryTimePeriod) {
  BridgeCore core(options());
  const auto t0 = Clock::now();
  const ClientId id = core.connect("c", t0);
  drain(core, id);
  core.tick(t0 + 100ms);
  EXPECT_TRUE(drain(core, id).empty());  // no sim time yet
  core.on_sample(aircraft_state(500));
  core.on_sample(aircraft_state(501));
  core.tick(t0 + 110ms);
  auto f = drain(core, id);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].data[0], opcode::kTime);
  EXPECT_EQ(u64_at(f[0].data, 1), 501'000'000ull);
  core.on_sample(aircraft_state(502));
  core.tick(t0 + 130ms);  // within time_period_ms
  EXPECT_TRUE(drain(core, id).empty());
  core.tick(t0 + 170ms);
  f = drain(core, id);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(u64_at(f[0].data, 1), 502'000'000ull);
  core.tick(t0 + 400ms);  // unchanged: not sent again
  EXPECT_TRUE(drain(core, id).empty());
  // A new run starts over at 0: the clock follows (a sample only a little older does not move it back).
  core.on_sample(aircraft_state(5000));
  core.on_sample(aircraft_state(4999));
  EXPECT_EQ(core.sim_time_ns(), 5'000'000'000u);
  core.on_sample(aircraft_state(0));
  EXPECT_EQ(core.sim_time_ns(), 0u);
  // Only the loop drives the clock: neither an event nor a restarted bank's health at t = 0 is a new run.
  core.on_sample(aircraft_state(7000));
  core.on_sample(surface_health("left_amt", 0.0));
  msg::Event e;
  e.serial(1);
  e.id(msg::EVENT_INPUT_LOST);
  e.severity(msg::SEVERITY_WARNING);
  e.source("plant");
  e.step(7000);
  e.sim_time_s(7.0);
  core.on_sample(sample_of(topic::kEvent, encode<msg::EventPubSubType>(e)));
  EXPECT_EQ(core.sim_time_ns(), 7'000'000'000u);
}

// ---- fault commands ----

TEST(BridgeCore, FaultCommandsAreRefusedUnlessAllowed) {
  BridgeCore core(options(false));
  const ClientId id = core.connect("c", Clock::now());
  drain(core, id);
  core.on_text(id, advertise_json_of({{1, "fcs/fault_command", "json"}}));
  const std::string m = client_message(1, R"({"surface": "left_elevon", "type": "stuck"})");
  core.on_binary(id, reinterpret_cast<const std::uint8_t*>(m.data()), m.size());
  const auto s = statuses(drain(core, id));
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0]["level"], 2);
  EXPECT_NE(s[0]["message"].get<std::string>().find("--allow-fault-commands"), std::string::npos);
  EXPECT_NE(s[1]["message"].get<std::string>().find("client message refused: client publishing is off"),
            std::string::npos);
  EXPECT_TRUE(core.take_fault_commands().empty());
}

TEST(BridgeCore, EachClientTopicNeedsItsOwnFlag) {
  CoreOptions o = options(true);  // fault commands, not parameter changes
  BridgeCore core(o);
  const ClientId id = core.connect("c", Clock::now());
  const json info = json::parse(drain(core, id)[0].data);
  EXPECT_EQ(info["metadata"]["fcs.fault_commands"], "allowed");
  EXPECT_EQ(info["metadata"]["fcs.parameter_changes"], "off");
  core.on_text(id, advertise_json_of({{1, "fcs/fault_command", "json"}, {2, "fcs/parameter_request", "json"}}));
  auto s = statuses(drain(core, id));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0]["message"], "fcs-bridge: parameter requests need fcs-bridge --allow-parameter-changes");
  const std::string m = client_message(2, R"({"key": "controller.k1", "value": 2.5})");
  core.on_binary(id, reinterpret_cast<const std::uint8_t*>(m.data()), m.size());
  s = statuses(drain(core, id));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NE(s[0]["message"].get<std::string>().find("client channel 2 was not advertised"), std::string::npos);
  EXPECT_TRUE(core.take_parameter_requests().empty());

  o.allow_fault_commands = false;
  o.allow_parameter_changes = true;
  BridgeCore params(o);
  const ClientId p = params.connect("p", Clock::now());
  const json pinfo = json::parse(drain(params, p)[0].data);
  EXPECT_EQ(pinfo["capabilities"], json::array({"time", "clientPublish"}));
  EXPECT_EQ(pinfo["metadata"]["fcs.parameter_changes"], "allowed");
  params.on_text(p, advertise_json_of({{1, "fcs/fault_command", "json"}, {2, "fcs/parameter_request", "json"}}));
  s = statuses(drain(params, p));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0]["message"], "fcs-bridge: fault commands need fcs-bridge --allow-fault-commands");
}

TEST(BridgeCore, AllowedParameterRequestIsCheckedPublishedAndItsAcknowledgementReported) {
  CoreOptions o = options(false);
  o.allow_parameter_changes = true;
  BridgeCore core(o);
  const ClientId id = core.connect("c", Clock::now());
  drain(core, id);
  core.on_text(id, advertise_json_of({{7, "fcs/parameter_request", "json"}}));
  EXPECT_TRUE(statuses(drain(core, id)).empty());
  const auto send = [&](const std::string& payload) {
    const std::string m = client_message(7, payload);
    core.on_binary(id, reinterpret_cast<const std::uint8_t*>(m.data()), m.size());
  };
  // Unknown key, wrong type, out of range, not tunable: refused with the reason, nothing published.
  send(R"({"key": "controller.k9", "value": 2})");
  send(R"({"key": "controller.k1", "value": "fast"})");
  send(R"({"key": "controller.k1", "value": -1})");
  send(R"({"key": "step_s", "value": 0.002})");
  auto s = statuses(drain(core, id));
  ASSERT_EQ(s.size(), 4u);
  for (const auto& st : s) {
    EXPECT_EQ(st["level"], 2);
    EXPECT_NE(st["message"].get<std::string>().find("fcs-bridge: parameter request refused: "), std::string::npos)
        << st;
  }
  EXPECT_NE(s[0]["message"].get<std::string>().find("controller.k9"), std::string::npos) << s[0];
  EXPECT_NE(s[1]["message"].get<std::string>().find("controller.k1"), std::string::npos) << s[1];
  EXPECT_NE(s[2]["message"].get<std::string>().find("controller.k1"), std::string::npos) << s[2];
  EXPECT_NE(s[3]["message"].get<std::string>().find("step_s"), std::string::npos) << s[3];
  EXPECT_TRUE(core.take_parameter_requests().empty());

  send(R"({"key": "controller.k1", "value": 2.5, "at_step": 1500})");
  const auto requests = core.take_parameter_requests();
  ASSERT_EQ(requests.size(), 1u);
  const bus::ParameterRequest& r = requests[0];
  EXPECT_EQ(r.key, "controller.k1");
  EXPECT_EQ(r.at_step, 1500);
  EXPECT_GT(r.request_id, 1000u);
  EXPECT_EQ(node::tunable_value_of(r.setting).text(), "2.5");
  s = statuses(drain(core, id));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0]["level"], 0);
  EXPECT_EQ(s[0]["message"], "fcs-bridge: parameter request " + std::to_string(r.request_id) +
                                 " (controller.k1 = 2.5) published; waiting for the service owning it");

  core.on_sample(parameter_ack(r.request_id + 1, bus::ParameterOutcome::PARAMETER_APPLIED, 10, "x"));  // not ours
  EXPECT_TRUE(statuses(drain(core, id)).empty());
  core.on_sample(parameter_ack(r.request_id, bus::ParameterOutcome::PARAMETER_SCHEDULED, 1500, "scheduled"));
  core.on_sample(parameter_ack(r.request_id, bus::ParameterOutcome::PARAMETER_APPLIED, 1500, "k1 1.5 -> 2.5"));
  core.on_sample(parameter_ack(r.request_id, bus::ParameterOutcome::PARAMETER_APPLIED, 1500, "again"));  // answered
  s = statuses(drain(core, id));
  ASSERT_EQ(s.size(), 2u);
  const std::string what = "parameter request " + std::to_string(r.request_id) + " (controller.k1)";
  EXPECT_EQ(s[0]["message"], "controller scheduled " + what + " from step 1500: scheduled");
  EXPECT_EQ(s[1]["message"], "controller applied " + what + " from step 1500: k1 1.5 -> 2.5");

  send(R"({"key": "controller.k1", "value": [1, 2]})");
  s = statuses(drain(core, id));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NE(s[0]["message"].get<std::string>().find("controller.k1"), std::string::npos) << s[0];
  send(R"({"key": "controller.k1", "value": 3})");
  const auto refused = core.take_parameter_requests();
  ASSERT_EQ(refused.size(), 1u);
  drain(core, id);
  core.on_sample(parameter_ack(refused[0].request_id, bus::ParameterOutcome::PARAMETER_REFUSED, 20, "not now"));
  s = statuses(drain(core, id));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0]["level"], 2);
  EXPECT_EQ(s[0]["message"], "controller refused parameter request " + std::to_string(refused[0].request_id) +
                                 " (controller.k1): not now");

  send(R"({"key": "controller.k1", "value": 3})");
  const auto failed = core.take_parameter_requests();
  ASSERT_EQ(failed.size(), 1u);
  drain(core, id);
  core.parameter_request_failed(failed[0], "the writer refused it");
  s = statuses(drain(core, id));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NE(s[0]["message"].get<std::string>().find("was not published: the writer refused it"), std::string::npos);
}

TEST(ParameterJson, RefusesMalformedRequestsNamingTheField) {
  const auto refusal = [](const std::string& text) -> std::string {
    try {
      parameter_request_of_json(text, 1);
    } catch (const ParameterJsonError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(refusal("{"), "the parameter request is not JSON");
  EXPECT_EQ(refusal("[1]"), "the parameter request must be a JSON object, got [1]");
  EXPECT_EQ(refusal(R"({"value": 1})"), "the parameter request needs a string 'key'");
  EXPECT_EQ(refusal(R"({"key": "controller.k1"})"), "the parameter request needs 'value'");
  EXPECT_EQ(refusal(R"({"key": "controller.k1", "value": 1, "when": 3})"),
            "unknown field 'when' in the parameter request (key, value, at_step)");
  EXPECT_EQ(refusal(R"({"key": "controller.k1", "value": 1, "at_step": -2})"),
            "'at_step' must be a step (>= 0) or -1 (the next step), got -2");
  EXPECT_EQ(refusal(R"({"key": "allocator.weights_B", "value": [1, "a"]})"),
            "'value' of allocator.weights_B: a list holds numbers only, got \"a\"");
  EXPECT_EQ(refusal(R"({"key": "controller.k1", "value": {}})"),
            "'value' of controller.k1 must be a number, a list of numbers or a name, got {}");
  // What the schema says of each (the same text fcs-param set prints).
  EXPECT_EQ(refusal(R"({"key": "controller.k1", "value": -1})"),
            config::check_tunable("controller.k1", config::tunable_value_of_text("controller.k1", "-1")));
}

TEST(ParameterJson, GivesTheRequestFcsParamWouldSend) {
  for (const auto& [json_value, text] :
       std::vector<std::pair<std::string, std::string>>{{"[1, 1, 2, 1, 1]", "1,1,2,1,1"}, {"\"wls\"", "wls"}}) {
    const std::string key = json_value[0] == '[' ? "allocator.weights_B" : "allocator";
    const bus::ParameterRequest r =
        parameter_request_of_json(R"({"key": ")" + key + R"(", "value": )" + json_value + "}", 42);
    EXPECT_EQ(r.request_id, 42u);
    EXPECT_EQ(r.at_step, -1);
    EXPECT_EQ(r.setting, node::setting_sample(config::tunable_value_of_text(key, text))) << key;
  }
}

TEST(BridgeCore, AllowedFaultCommandIsConvertedPublishedAndItsAcknowledgementReported) {
  BridgeCore core(options(true));
  const ClientId id = core.connect("c", Clock::now());
  const json info = json::parse(drain(core, id)[0].data);
  EXPECT_EQ(info["capabilities"], json::array({"time", "clientPublish"}));
  EXPECT_EQ(info["supportedEncodings"], json::array({"json"}));
  core.on_text(
      id, advertise_json_of(
              {{3, "fcs/fault_command", "json"}, {4, "fcs/aircraft_state", "json"}, {5, "fcs/fault_command", "cdr"}}));
  auto s = statuses(drain(core, id));
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NE(s[0]["message"].get<std::string>().find(
                "publish only fcs/fault_command and fcs/parameter_request, not 'fcs/aircraft_state'"),
            std::string::npos);
  EXPECT_NE(s[1]["message"].get<std::string>().find("takes the encoding 'json', not 'cdr'"), std::string::npos);

  const auto send = [&](std::uint32_t channel, const std::string& payload) {
    const std::string m = client_message(channel, payload);
    core.on_binary(id, reinterpret_cast<const std::uint8_t*>(m.data()), m.size());
  };
  send(5, R"({"surface": "left_elevon", "type": "stuck"})");
  send(3, R"({"surface": "left_elevonx", "type": "stuck", "angle_deg": 3})");
  send(3, R"({"surface": "left_elevon", "type": "stuck", "angle_deg": 80})");
  s = statuses(drain(core, id));
  ASSERT_EQ(s.size(), 3u);
  EXPECT_NE(s[0]["message"].get<std::string>().find("client channel 5 was not advertised"), std::string::npos);
  EXPECT_EQ(s[1]["message"],
            "fcs-bridge: fault command refused: unknown surface 'left_elevonx' (the surfaces: left_elevon, "
            "right_elevon, pitch_flap, left_amt, right_amt)");
  EXPECT_NE(s[2]["message"].get<std::string>().find("outside the surface's limits"), std::string::npos) << s[2];
  EXPECT_TRUE(core.take_fault_commands().empty());

  send(3, R"({"surface": "left_elevon", "type": "stuck", "angle_deg": 3, "at_s": 2})");
  const auto commands = core.take_fault_commands();
  ASSERT_EQ(commands.size(), 1u);
  const bus::FaultCommand& c = commands[0];
  EXPECT_EQ(c.surface, "left_elevon");
  EXPECT_EQ(c.type, bus::FaultType::FAULT_STUCK);
  EXPECT_TRUE(c.stuck_at_given_angle);
  EXPECT_DOUBLE_EQ(c.stuck_angle_rad, 3 * kRadPerDeg);
  EXPECT_DOUBLE_EQ(c.activation_time_s, 2.0);
  const std::uint64_t cid = c.command_id;  // from options().command_ids, strictly increasing
  EXPECT_GT(cid, 1000u);
  s = statuses(drain(core, id));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0]["level"], 0);
  EXPECT_NE(s[0]["message"].get<std::string>().find("fault command " + std::to_string(cid) +
                                                    " (stuck on left_elevon) published"),
            std::string::npos);

  core.on_sample(surface_health("left_elevon", 0.1, 999));  // another command's: not ours
  EXPECT_TRUE(statuses(drain(core, id)).empty());
  core.on_sample(surface_health("left_elevon", 0.1, cid, false, "stuck scheduled at 2 s"));
  s = statuses(drain(core, id));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0]["message"],
            "actuator_bank accepted fault command " + std::to_string(cid) + " for left_elevon: stuck scheduled at 2 s");

  send(3, R"({"surface": "right_amt", "type": "float"})");
  const auto refused = core.take_fault_commands();
  ASSERT_EQ(refused.size(), 1u);
  drain(core, id);
  core.on_sample(surface_health("right_amt", 0.2, refused[0].command_id, true, "too late"));
  s = statuses(drain(core, id));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0]["level"], 2);
  EXPECT_NE(s[0]["message"].get<std::string>().find("actuator_bank refused fault command"), std::string::npos);

  send(3, R"({"surface": "right_amt", "type": "float"})");
  const auto failed = core.take_fault_commands();
  ASSERT_EQ(failed.size(), 1u);
  drain(core, id);
  core.fault_command_failed(failed[0], "the writer refused it");
  s = statuses(drain(core, id));
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NE(s[0]["message"].get<std::string>().find("was not published: the writer refused it"), std::string::npos);
}

// ---- the JSON fault command: fcs-fault's check ----

const std::array<SurfaceLimits, kSurfaces> kLimits = [] {
  std::array<SurfaceLimits, kSurfaces> l{};
  for (auto& s : l) s = SurfaceLimits{-30 * kRadPerDeg, 30 * kRadPerDeg, 1.0, 0.0};
  return l;
}();

std::string refusal(const std::string& text) {
  try {
    fault_commands_of_json(text, kLimits, 1);
  } catch (const tools::FaultArgsError& e) {
    return e.what();
  }
  return "";
}

TEST(FaultJson, RefusesWhatFcsFaultRefusesNamingTheField) {
  EXPECT_EQ(refusal("{"), "the fault command is not JSON");
  EXPECT_EQ(refusal("[1]"), "the fault command must be a JSON object, got an array");
  EXPECT_EQ(refusal(R"({"type": "stuck"})"), "the fault command needs 'surface'");
  EXPECT_EQ(refusal(R"({"surface": "left_elevon"})"), "the fault command needs 'type'");
  EXPECT_EQ(refusal(R"({"surface": "left_elevon", "type": "stuck", "colour": 1})"),
            "unknown field 'colour' in the fault command");
  EXPECT_EQ(refusal(R"({"surface": "left_elevon", "type": "stuck", "angle_deg": "3"})"),
            "'angle_deg' must be a number, got a string");
  EXPECT_EQ(refusal(R"({"surface": 3, "type": "stuck"})"), "'surface' must be a string, got a number");
  EXPECT_EQ(refusal(R"({"surface": "left_wing", "type": "stuck"})"),
            "unknown surface 'left_wing' (the surfaces: left_elevon, right_elevon, pitch_flap, left_amt, right_amt)");
  EXPECT_EQ(refusal(R"({"surface": "left_elevon", "type": "melted"})"),
            "unknown fault type 'melted' (the types: stuck, hardover, float, loss_of_effectiveness, bias, "
            "rate_degradation, deadzone_growth, backlash_growth, oscillation)");
  EXPECT_EQ(refusal(R"({"surface": "left_elevon", "type": "stuck", "factor": 0.5})"),
            "'factor' does not apply to a stuck fault (stuck takes 'angle_deg')");
  EXPECT_EQ(refusal(R"({"surface": "left_elevon", "type": "float", "mode": "solid"})"),
            "'mode' does not apply to a float fault (float takes no parameter)");
  EXPECT_EQ(refusal(R"({"surface": "left_elevon", "type": "loss_of_effectiveness"})"),
            "loss_of_effectiveness needs 'factor'");
  EXPECT_EQ(refusal(R"({"surface": "left_elevon", "type": "oscillation", "amplitude_deg": 1})"),
            "oscillation needs 'frequency_hz'");
  EXPECT_EQ(refusal(R"({"surface": "left_elevon", "type": "hardover", "direction": "sideways"})"),
            "'direction' must be latched, upper or lower, got 'sideways'");
  EXPECT_NE(refusal(R"({"surface": "left_elevon", "type": "loss_of_effectiveness", "factor": 1.5})")
                .find("factor must be in [0, 1]"),
            std::string::npos);
  EXPECT_NE(refusal(R"({"surface": "left_elevon", "type": "stuck", "at_s": -1})").find("activation time"),
            std::string::npos);
  EXPECT_EQ(refusal(R"({"surface": "left_elevon", "type": "none", "angle_deg": 1})"),
            "clearing (type 'none') takes no 'angle_deg'");
  EXPECT_EQ(refusal(R"({"surface": "all", "type": "stuck"})"),
            "unknown surface 'all' (the surfaces: left_elevon, right_elevon, pitch_flap, left_amt, right_amt)");
}

TEST(FaultJson, GivesTheCommandFcsFaultWouldSend) {
  tools::FaultArgs a;
  a.surface = "pitch_flap";
  a.type = "oscillation";
  a.amplitude_deg = 2.0;
  a.frequency_hz = 3.0;
  a.mode = "solid";
  a.at_s = 4.0;
  a.duration_s = 1.5;
  const auto from_json = fault_commands_of_json(
      R"({"surface": "pitch_flap", "type": "oscillation", "amplitude_deg": 2, "frequency_hz": 3, "mode": "solid",
          "at_s": 4, "duration_s": 1.5})",
      kLimits, 77);
  ASSERT_EQ(from_json.size(), 1u);
  EXPECT_EQ(from_json[0], tools::inject_command(a, kLimits, 77));
  // The same refusal, worded for a flag or for a field.
  a.frequency_hz.reset();
  EXPECT_THROW(
      {
        try {
          tools::inject_command(a, kLimits, 1);
        } catch (const tools::FaultArgsError& e) {
          EXPECT_STREQ(e.what(), "oscillation needs --frequency-hz");
          throw;
        }
      },
      tools::FaultArgsError);
}

TEST(FaultJson, NoneClearsOneSurfaceOrAll) {
  const auto one = fault_commands_of_json(R"({"surface": "right_elevon", "type": "none"})", kLimits, 10);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].type, bus::FaultType::FAULT_NONE);
  EXPECT_EQ(one[0].surface, "right_elevon");
  const auto all = fault_commands_of_json(R"({"surface": "all", "type": "none"})", kLimits, 10);
  ASSERT_EQ(all.size(), static_cast<std::size_t>(kSurfaces));
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].surface, kSurfaceNames[i]);
    EXPECT_EQ(all[i].command_id, 10 + i);
  }
}

// ---- samples ----

TEST(Samples, SimTimeOfEveryLoopTopicAndOfHealth) {
  const AxisVector r(0.1, 0.2, 0.3);
  EXPECT_EQ(sample_sim_time_ns(*recording::find_topic(topic::kReference),
                               encode<msg::ReferencePubSubType>(reference(42, 0.042, r)).data(),
                               encode<msg::ReferencePubSubType>(reference(42, 0.042, r)).size()),
            42'000'000ull);
  msg::SurfaceState ss;
  ss.step(19999);
  ss.sim_time_s(19.999);
  const auto ss_bytes = encode<msg::SurfaceStatePubSubType>(ss);
  EXPECT_EQ(sample_sim_time_ns(*recording::find_topic(topic::kSurfaceState), ss_bytes.data(), ss_bytes.size()),
            19'999'000'000ull);
  const BusSample h = surface_health("left_amt", 7.25);
  EXPECT_EQ(sample_sim_time_ns(*h.topic, h.bytes.data(), h.bytes.size()), 7'250'000'000ull);
  msg::Event e;  // begins with its serial, not a step: no sim time of its own
  e.serial(1);
  e.id(msg::EVENT_INPUT_LOST);
  e.sim_time_s(19.999);
  const auto e_bytes = encode<msg::EventPubSubType>(e);
  EXPECT_EQ(sample_sim_time_ns(*recording::find_topic(topic::kEvent), e_bytes.data(), e_bytes.size()), std::nullopt);
  const BusSample st = service_status("plant", msg::SERVICE_RUNNING);
  EXPECT_EQ(sample_sim_time_ns(*st.topic, st.bytes.data(), st.bytes.size()), std::nullopt);
  EXPECT_EQ(sample_key(*st.topic, st.bytes.data(), st.bytes.size()), "plant");
  const std::vector<std::uint8_t> short_bytes = {0, 1, 0, 0, 1, 2};
  EXPECT_EQ(sample_sim_time_ns(*recording::find_topic(topic::kAircraftState), short_bytes.data(), short_bytes.size()),
            std::nullopt);
  EXPECT_EQ(sample_key(*h.topic, short_bytes.data(), short_bytes.size()), "");
}

TEST(Samples, FaultCommandEncodesAsTheGeneratedType) {
  const auto c = fault_commands_of_json(R"({"surface": "left_amt", "type": "float", "at_s": 1})", kLimits, 5)[0];
  const auto bytes = encode_fault_command(c);
  EXPECT_EQ(bytes, encode<msg::FaultCommandPubSubType>(msg_of(c)));
  EXPECT_EQ(sample_key(*recording::find_topic(topic::kFaultCommand), bytes.data(), bytes.size()), "left_amt");
}

// ---- config ----

std::filesystem::path temp_dir(const std::string& name) {
  const auto d =
      std::filesystem::temp_directory_path() / ("fcs_bridge_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

TEST(BridgeConfig, TheShippedFileLoads) {
  const BridgeConfig c = load_bridge_config(FCS_SOURCE_DIR "/config/bridge.yaml");
  EXPECT_GT(c.client_queue_max_messages, 0u);
  EXPECT_GT(c.socket_buffer_max_bytes, 0u);
  EXPECT_GT(c.dashboard.redraw_rate_hz, 0.0);
  EXPECT_EQ(default_bridge_config_path(FCS_SOURCE_DIR "/config/services.yaml"),
            std::filesystem::path(FCS_SOURCE_DIR "/config/bridge.yaml").lexically_normal().string());
}

TEST(BridgeConfig, ErrorsNameTheKey) {
  const auto d = temp_dir("config");
  std::ifstream in(FCS_SOURCE_DIR "/config/bridge.yaml");
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto refusal_of = [&](const std::string& text) {
    const auto p = d / "bridge.yaml";
    std::ofstream(p) << text;
    try {
      load_bridge_config(p.string());
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const auto replace = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  EXPECT_NE(refusal_of(replace("time_period_ms: 50", "time_period_ms: -5"))
                .find("key 'time_period_ms': expected a finite number > 0, got '-5'"),
            std::string::npos);
  EXPECT_NE(refusal_of(replace("client_queue_max_messages:", "client_queue_max_messagez:"))
                .find("key 'client_queue_max_messagez' is not known here"),
            std::string::npos);
  EXPECT_NE(refusal_of(replace("  history_s: 20", "  history_s: ten")).find("key 'dashboard.history_s'"),
            std::string::npos);
  EXPECT_NE(refusal_of(good + "dispatch_period_ms: 3\n").find("appears twice"), std::string::npos);
  EXPECT_NE(refusal_of("bus_queue_max_samples: 10\n").find("is missing"), std::string::npos);
  EXPECT_NE(refusal_of(replace("bus_queue_max_samples: 20000", "bus_queue_max_samples: 2.5")).find("whole number"),
            std::string::npos);
  EXPECT_NE(refusal_of(replace("  events_shown: 100", "  events_shown: 0.5")).find("key 'dashboard.events_shown'"),
            std::string::npos);
  std::filesystem::remove_all(d);
}

// ---- static files ----

TEST(StaticFiles, ServesOnlyTheFilesOfTheRoot) {
  const auto d = temp_dir("web");
  std::ofstream(d / "index.html") << "<html></html>";
  std::ofstream(d / "app.mjs") << "export {};";
  std::filesystem::create_directories(d / "lib");
  std::ofstream(d / "lib" / "style.css") << "body {}";
  std::ofstream(d / ".secret") << "no";
  const StaticFiles files(d.string());
  EXPECT_EQ(files.size(), 3u);
  ASSERT_NE(files.find("/"), nullptr);
  EXPECT_EQ(files.find("/")->body, "<html></html>");
  EXPECT_EQ(files.find("/?run=1")->content_type, "text/html; charset=utf-8");
  ASSERT_NE(files.find("/app.mjs"), nullptr);
  EXPECT_EQ(files.find("/app.mjs")->content_type, "text/javascript; charset=utf-8");
  EXPECT_EQ(files.find("/lib/style.css")->content_type, "text/css; charset=utf-8");
  EXPECT_EQ(files.find("/.secret"), nullptr);
  EXPECT_EQ(files.find("/../index.html"), nullptr);
  EXPECT_EQ(files.find("/lib/../app.mjs"), nullptr);
  EXPECT_EQ(files.find("/etc/passwd"), nullptr);
  std::filesystem::remove(d / "index.html");
  EXPECT_THROW(StaticFiles{d.string()}, std::runtime_error);
  std::filesystem::remove_all(d);
  EXPECT_THROW(StaticFiles{d.string()}, std::runtime_error);
}

TEST(StaticFiles, TheDashboardIsThere) {
  const StaticFiles files(FCS_SOURCE_DIR "/web/dashboard");
  EXPECT_NE(files.find("/"), nullptr);
}

}  // namespace
}  // namespace fcs::bridge
