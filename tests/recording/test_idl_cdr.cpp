// fcs-export's IDL parser and CDR decoder against what Fast DDS's generated types serialize, with
// the IDL text fcs-record records (idl/fcs.idl).
#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <string>

#include "fcs/idl/fcsPubSubTypes.h"
#include "fcs/idl_cdr.hpp"
#include "fcs/idl_text.hpp"
#include "fcs/recording/topics.hpp"

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

template <class PubSub, class T>
std::vector<fcs::idl::Value> round_trip(T& sample, const char* type_name, std::vector<fcs::idl::Leaf>* leaves) {
  PubSub generated;
  SerializedPayload_t payload(generated.m_typeSize);
  EXPECT_TRUE(generated.serialize(&sample, &payload));
  static const fcs::idl::Schema schema{std::string(fcs::idl::fcs_idl_text())};
  const fcs::idl::Type* root = schema.find(type_name);
  EXPECT_NE(root, nullptr) << type_name;
  if (root == nullptr) return {};
  *leaves = fcs::idl::flatten(*root);
  std::vector<fcs::idl::Value> values;
  EXPECT_TRUE(fcs::idl::decode(*root, payload.data, payload.length, values));
  EXPECT_EQ(values.size(), leaves->size());
  // And back: the values encode to the bytes Fast DDS wrote (the fuzz seeds are made this way).
  EXPECT_EQ(fcs::idl::encode(*root, values), std::vector<std::uint8_t>(payload.data, payload.data + payload.length))
      << type_name;
  // One byte short: the decoder says so instead of reading past the end.
  std::vector<fcs::idl::Value> cut;
  EXPECT_FALSE(fcs::idl::decode(*root, payload.data, payload.length - 1, cut));
  return values;
}

std::size_t at(const std::vector<fcs::idl::Leaf>& leaves, const std::string& path) {
  for (std::size_t k = 0; k < leaves.size(); ++k)
    if (leaves[k].path == path) return k;
  ADD_FAILURE() << "no leaf " << path;
  return 0;
}

TEST(IdlCdr, DecodesWhatTheGeneratedTypesSerialize) {
  fcs::msg::AircraftState s;
  s.step(42);
  s.sim_time_s(0.042);
  s.x({0.1, -0.2, 0.3, -0.4, 0.5});
  s.publish_time_ns(123456789012345);
  std::vector<fcs::idl::Leaf> leaves;
  auto v = round_trip<fcs::msg::AircraftStatePubSubType>(s, "fcs::msg::AircraftState", &leaves);
  ASSERT_EQ(leaves.size(), 8U);
  EXPECT_EQ(v[at(leaves, "step")].i, 42);
  EXPECT_EQ(v[at(leaves, "sim_time_s")].f, 0.042);
  EXPECT_EQ(v[at(leaves, "x[3]")].f, -0.4);
  EXPECT_EQ(v[at(leaves, "publish_time_ns")].i, 123456789012345);

  fcs::msg::SurfaceCommand c;
  c.step(7);
  c.u({1, 2, 3, 4, 5});
  c.allocation_error(0.25);
  c.saturated({true, false, true, false, true});
  v = round_trip<fcs::msg::SurfaceCommandPubSubType>(c, "fcs::msg::SurfaceCommand", &leaves);
  EXPECT_EQ(v[at(leaves, "u[4]")].f, 5.0);
  EXPECT_EQ(v[at(leaves, "allocation_error")].f, 0.25);
  EXPECT_TRUE(v[at(leaves, "saturated[2]")].b);
  EXPECT_FALSE(v[at(leaves, "saturated[3]")].b);

  fcs::msg::ServiceStatus st;
  st.service("allocator");
  st.state(fcs::msg::SERVICE_RUNNING);
  st.mode("lockstep");
  st.deadline_misses_offered(3);
  st.loop().steps_processed(1000);
  st.loop().processing_time_mean_us(12.5);
  st.detail("in the loop, \"quoted\"");
  v = round_trip<fcs::msg::ServiceStatusPubSubType>(st, "fcs::msg::ServiceStatus", &leaves);
  EXPECT_EQ(v[at(leaves, "service")].s, "allocator");
  EXPECT_EQ(v[at(leaves, "state")].s, "SERVICE_RUNNING");
  EXPECT_EQ(v[at(leaves, "mode")].s, "lockstep");
  EXPECT_EQ(v[at(leaves, "deadline_misses_offered")].u, 3U);
  EXPECT_EQ(v[at(leaves, "loop.steps_processed")].u, 1000U);
  EXPECT_EQ(v[at(leaves, "loop.processing_time_mean_us")].f, 12.5);
  EXPECT_EQ(v[at(leaves, "detail")].s, "in the loop, \"quoted\"");

  fcs::msg::SurfaceHealth h;
  h.surface("right_amt");
  h.step(-1);
  h.active_fault(fcs::msg::FAULT_OSCILLATION);
  h.detail("oscillating");
  v = round_trip<fcs::msg::SurfaceHealthPubSubType>(h, "fcs::msg::SurfaceHealth", &leaves);
  EXPECT_EQ(v[at(leaves, "surface")].s, "right_amt");
  EXPECT_EQ(v[at(leaves, "step")].i, -1);
  EXPECT_EQ(v[at(leaves, "active_fault")].s, "FAULT_OSCILLATION");
  EXPECT_EQ(v[at(leaves, "detail")].s, "oscillating");
}

TEST(IdlCdr, ParseErrorsNameTheLine) {
  try {
    fcs::idl::Schema s("module m {\n  struct S {\n    sequence<long> xs;\n  };\n};\n");
    FAIL() << "parsed a sequence";
  } catch (const fcs::idl::IdlError& e) {
    EXPECT_NE(std::string(e.what()).find("IDL line 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fcs::idl::Schema("struct A { Unknown u; };"), fcs::idl::IdlError);
  const fcs::idl::Schema ok("module a { enum E { X, Y }; module b { struct S { E e; long long n[2][3]; }; }; };");
  const fcs::idl::Type* s = ok.find("a::b::S");
  ASSERT_NE(s, nullptr);
  const auto leaves = fcs::idl::flatten(*s);
  ASSERT_EQ(leaves.size(), 7U);
  EXPECT_EQ(leaves[6].path, "n[1][2]");
}

}  // namespace
