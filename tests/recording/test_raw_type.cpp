// The raw-bytes TopicDataType keeps a sample's serialized payload exactly, republishes
// it unchanged, computes the same instance key as the generated type, and the topic table matches
// the IDL; raw endpoints on the services' Bus reach typed ones both ways (DDS domain 201).
#include <gtest/gtest.h>

#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <chrono>
#include <cstring>
#include <string>
#include <thread>

#include "fcs/dds/bus.hpp"
#include "fcs/dds/raw.hpp"
#include "fcs/dds/topics.hpp"
#include "fcs/idl/fcsPubSubTypes.h"
#include "fcs/idl_text.hpp"
#include "fcs/recording/topics.hpp"

namespace {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;
using fcs::dds::RawSample;
using fcs::dds::RawTopicType;

TEST(RawTopicType, KeepsTheExactPayloadAndTheKey) {
  fcs::msg::SurfaceHealth h;
  h.surface("pitch_flap");
  h.step(1234);
  h.sim_time_s(1.234);
  h.active_fault(fcs::msg::FAULT_STUCK);
  h.effectiveness(0.5);
  h.detail("stuck at -0.1 rad");
  fcs::msg::SurfaceHealthPubSubType generated;
  SerializedPayload_t published(generated.m_typeSize);
  ASSERT_TRUE(generated.serialize(&h, &published));

  RawTopicType raw(std::make_unique<fcs::msg::SurfaceHealthPubSubType>());
  EXPECT_EQ(raw.getName(), std::string("fcs::msg::SurfaceHealth"));
  EXPECT_EQ(raw.m_typeSize, generated.m_typeSize);
  EXPECT_TRUE(raw.m_isGetKeyDefined);
  RawSample* sample = static_cast<RawSample*>(raw.createData());
  ASSERT_TRUE(raw.deserialize(&published, sample));
  ASSERT_EQ(sample->bytes.size(), published.length);
  EXPECT_EQ(std::memcmp(sample->bytes.data(), published.data, published.length), 0);
  EXPECT_EQ(raw.getSerializedSizeProvider(sample)(), published.length);

  // Republished byte for byte.
  SerializedPayload_t again(raw.m_typeSize);
  ASSERT_TRUE(raw.serialize(sample, &again));
  ASSERT_EQ(again.length, published.length);
  EXPECT_EQ(std::memcmp(again.data, published.data, published.length), 0);
  EXPECT_EQ(again.encapsulation, published.encapsulation);

  // Same instance as the generated type computes.
  InstanceHandle_t expected;
  InstanceHandle_t got;
  ASSERT_TRUE(generated.getKey(&h, &expected));
  ASSERT_TRUE(raw.getKey(sample, &got));
  EXPECT_EQ(got, expected);

  // And it decodes back.
  fcs::msg::SurfaceHealth back;
  ASSERT_TRUE(fcs::dds::decode(generated, sample->bytes.data(), sample->bytes.size(), &back));
  EXPECT_EQ(back.surface().to_string(), "pitch_flap");
  EXPECT_EQ(back.step(), 1234);
  EXPECT_EQ(back.detail().to_string(), "stuck at -0.1 rad");
  EXPECT_FALSE(fcs::dds::decode(generated, sample->bytes.data(), 10, &back));  // cut short
  raw.deleteData(sample);
}

TEST(Topics, TableMatchesTheGeneratedTypesAndTheIdl) {
  ASSERT_EQ(fcs::recording::topics().size(), 13U);
  const std::string idl(fcs::idl::fcs_idl_text());
  for (const auto& t : fcs::recording::topics()) {
    auto type = t.make_type();
    EXPECT_EQ(type->getName(), t.type_name) << t.name;
    EXPECT_EQ(type->m_isGetKeyDefined, t.keyed) << t.name;
    const std::string struct_name = t.type_name.substr(t.type_name.rfind(':') + 1);
    EXPECT_NE(idl.find("struct " + struct_name + " {"), std::string::npos) << struct_name;
  }
  EXPECT_EQ(fcs::recording::parse_topic_list("aircraft_state, fcs/surface_state,aircraft_state").size(), 2U);
  EXPECT_THROW(fcs::recording::parse_topic_list("fcs/nope"), std::invalid_argument);
}

// Runs `events` until `done` or 5 s.
template <class Done>
bool pump_until(fcs::dds::EventQueue& events, Done done) {
  const auto until = fcs::dds::Clock::now() + std::chrono::seconds(5);
  while (!done() && fcs::dds::Clock::now() < until) {
    fcs::dds::EventQueue::Event e;
    if (events.pop_until(fcs::dds::Clock::now() + std::chrono::milliseconds(10), e)) e();
  }
  return done();
}

class RawBus : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { fcs::dds::load_qos_profiles(FCS_SOURCE_DIR "/config/qos/fcs_profiles.xml"); }
  static fcs::dds::ParticipantOptions options(const std::string& name) {
    return fcs::dds::participant_options(name, 201, fcs::dds::Role::kTool, "raw-bus-test");
  }
};

TEST_F(RawBus, RawWriterReachesTypedAndRawReadersByteForByte) {
  namespace topic = fcs::dds::topic;
  const char* profile = fcs::dds::profile::kSurfaceKeyedWriter;
  fcs::dds::EventQueue events;
  fcs::dds::Bus writer_bus(options("raw-writer"), events);
  fcs::dds::Bus typed_bus(options("typed-reader"), events);
  fcs::dds::Bus raw_bus(options("raw-reader"), events);

  std::mutex mutex;
  std::vector<std::string> typed_surfaces;
  std::vector<std::vector<std::uint8_t>> raw_payloads;
  std::vector<fcs::dds::RawSampleInfo> raw_infos;
  typed_bus.reader<fcs::msg::SurfaceHealth>(topic::kSurfaceHealth, fcs::dds::profile::kSurfaceKeyedReader, {},
                                            fcs::dds::Dispatch::kQueued,
                                            [&](const fcs::msg::SurfaceHealth& h, const fcs::dds::SampleMeta&) {
                                              std::lock_guard<std::mutex> lock(mutex);
                                              typed_surfaces.push_back(h.surface().to_string());
                                            });
  raw_bus.raw_reader(topic::kSurfaceHealth, fcs::dds::profile::kSurfaceKeyedReader, {"raw-writer"},
                     [&](const RawSample& s, const fcs::dds::RawSampleInfo& info) {
                       std::lock_guard<std::mutex> lock(mutex);
                       raw_payloads.push_back(s.bytes);
                       raw_infos.push_back(info);
                     });
  fcs::dds::RawWriter& w = writer_bus.raw_writer(topic::kSurfaceHealth, profile, {"typed-reader", "raw-reader"});
  ASSERT_TRUE(pump_until(events, [&] { return w.matched() && raw_bus.all_matched(); })) << writer_bus.unmatched();

  fcs::msg::SurfaceHealth h;
  h.surface("pitch_flap");
  h.step(7);
  h.detail("written raw");
  fcs::msg::SurfaceHealthPubSubType generated;
  SerializedPayload_t payload(generated.m_typeSize);
  ASSERT_TRUE(generated.serialize(&h, &payload));
  const std::vector<std::uint8_t> bytes(payload.data, payload.data + payload.length);
  ASSERT_TRUE(w.write(RawSample{bytes, {}}));
  ASSERT_TRUE(w.wait_for_acknowledgments(std::chrono::seconds(2)));
  ASSERT_TRUE(pump_until(events, [&] {
    std::lock_guard<std::mutex> lock(mutex);
    return !typed_surfaces.empty() && !raw_payloads.empty();
  }));
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(typed_surfaces, std::vector<std::string>{"pitch_flap"});
  ASSERT_EQ(raw_payloads.size(), 1U);
  EXPECT_EQ(raw_payloads[0], bytes);
  EXPECT_TRUE(raw_infos[0].valid);
  EXPECT_EQ(raw_infos[0].sequence, 1);
  EXPECT_GT(raw_infos[0].received_ns, 0U);
  EXPECT_EQ(raw_bus.participant_of(raw_infos[0].publication_handle), "raw-writer");
}

TEST_F(RawBus, ReaderWithoutHandlerKeepsSamplesForTakeAndCountsNothingLost) {
  namespace topic = fcs::dds::topic;
  fcs::dds::EventQueue events;
  fcs::dds::Bus writer_bus(options("event-writer"), events);
  fcs::dds::Bus reader_bus(options("event-taker"), events);
  fcs::dds::RawReader& r =
      reader_bus.raw_reader(topic::kEvent, fcs::dds::profile::recorder_reader(topic::kEvent), {"event-writer"});
  fcs::dds::Writer<fcs::msg::Event>& w =
      writer_bus.writer<fcs::msg::Event>(topic::kEvent, fcs::dds::profile::kEventWriter, {"event-taker"});
  ASSERT_TRUE(pump_until(events, [&] { return w.matched() && r.matched(); }));
  for (std::uint64_t serial = 1; serial <= 3; ++serial) {
    fcs::msg::Event e;
    e.serial(serial);
    e.source("test");
    ASSERT_TRUE(w.write(e));
  }
  ASSERT_TRUE(w.wait_for_acknowledgments(std::chrono::seconds(2)));
  RawSample s;
  fcs::dds::RawSampleInfo info;
  std::vector<std::uint64_t> serials;
  fcs::msg::EventPubSubType generated;
  while (r.take(s, info)) {
    fcs::msg::Event e;
    ASSERT_TRUE(fcs::dds::decode(generated, s.bytes.data(), s.bytes.size(), &e));
    serials.push_back(e.serial());
  }
  EXPECT_EQ(serials, (std::vector<std::uint64_t>{1, 2, 3}));
  EXPECT_EQ(r.lost(), 0);
  EXPECT_EQ(r.rejected(), 0);
  EXPECT_TRUE(r.reliable());
  EXPECT_TRUE(r.transient_local());
}

TEST_F(RawBus, OneParticipantTakesATopicTypedOrRawNotBoth) {
  namespace topic = fcs::dds::topic;
  fcs::dds::EventQueue events;
  fcs::dds::Bus bus(options("mixed"), events);
  fcs::dds::RawWriter& w = bus.raw_writer(topic::kFaultCommand, fcs::dds::profile::kSurfaceKeyedWriter, {});
  EXPECT_THROW(bus.reader<fcs::msg::FaultCommand>(topic::kFaultCommand, fcs::dds::profile::kSurfaceKeyedReader, {},
                                                  fcs::dds::Dispatch::kQueued,
                                                  [](const fcs::msg::FaultCommand&, const fcs::dds::SampleMeta&) {}),
               std::logic_error);
  fcs::dds::Bus other(options("other"), events);
  fcs::dds::RawReader& foreign =
      other.raw_reader(topic::kFaultCommand, fcs::dds::profile::kSurfaceKeyedReader, {"mixed"});
  ASSERT_TRUE(pump_until(events, [&] { return foreign.matched(); }));
  EXPECT_THROW(bus.remove(foreign), std::logic_error);  // not one of its endpoints
  bus.remove(w);                                        // deletes the DataWriter: the reader loses its match
  EXPECT_TRUE(pump_until(events, [&] { return foreign.matches() == 0; }));
}

}  // namespace
