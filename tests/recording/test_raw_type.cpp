// fcs_recording: the raw-bytes TopicDataType keeps a sample's serialized payload exactly, republishes
// it unchanged, computes the same instance key as the generated type, and the topic table matches
// the IDL.
#include <gtest/gtest.h>

#include <fastdds/rtps/common/InstanceHandle.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstring>
#include <string>

#include "fcs/idl/fcsPubSubTypes.h"
#include "fcs/idl_text.hpp"
#include "fcs/recording/raw_type.hpp"
#include "fcs/recording/topics.hpp"

namespace {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;
using fcs::recording::RawSample;
using fcs::recording::RawTopicType;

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
  ASSERT_TRUE(fcs::recording::decode(generated, sample->bytes.data(), sample->bytes.size(), &back));
  EXPECT_EQ(back.surface().to_string(), "pitch_flap");
  EXPECT_EQ(back.step(), 1234);
  EXPECT_EQ(back.detail().to_string(), "stuck at -0.1 rad");
  EXPECT_FALSE(fcs::recording::decode(generated, sample->bytes.data(), 10, &back));  // cut short
  raw.deleteData(sample);
}

TEST(Topics, TableMatchesTheGeneratedTypesAndTheIdl) {
  ASSERT_EQ(fcs::recording::topics().size(), 10U);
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

}  // namespace
