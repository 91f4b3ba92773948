// Bus-sample validation (SPEC §9): every number a service would apply is finite and plausible (the
// checks fcs-idlgen generates from idl/fcs.idl's units and ranges), each stream's steps come once, in
// order, with their own sim time, an event names what its id says, and a payload's strings keep
// their IDL bounds. Table-driven over the fields.
#include "fcs/bus/bus_table.hpp"
#include "fcs/bus/types.hpp"
#include "fcs/dds/bus.hpp"
#include "fcs/node/node.hpp"
#include "fcs/node/samples.hpp"
#include "fcs/trace.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>

namespace {

using fcs::bus::check_values;
using fcs::bus::Rejection;
namespace bus = fcs::bus;
namespace msg = fcs::msg;

bus::SampleLimits limits() { return {3.14, 100.0, 1e4}; }

const double kNaN = std::numeric_limits<double>::quiet_NaN();

template <class T>
struct Case {
  const char* what;
  std::function<void(T&)> spoil;
  Rejection expected;
};

template <class T>
void expect_cases(const T& good, const std::vector<Case<T>>& cases) {
  ASSERT_FALSE(check_values(good, limits()).has_value()) << "the unspoilt sample must pass";
  for (const auto& c : cases) {
    T s = good;
    c.spoil(s);
    const auto v = check_values(s, limits());
    ASSERT_TRUE(v.has_value()) << c.what << " was accepted";
    EXPECT_EQ(v->reason, c.expected) << c.what << ": " << v->why;
    EXPECT_FALSE(v->why.empty()) << c.what;
  }
}

TEST(SampleValidation, SurfaceStateGammaAndTheHealthTheAllocatorUses) {
  bus::SurfaceState good;
  good.step = 3;
  good.sim_time_s = 0.003;
  good.gamma = {0.1, -0.1, 0.0, 0.2, 0.3};
  good.effectiveness = {1.0, 0.5, 0.0, 1.0, 1.0};
  good.r = {0.08, 0.0, 0.17};
  good.v = {1.0, -2.0, 0.5};
  good.u = {0.1, -0.1, 0.0, 0.2, 0.3};
  using S = bus::SurfaceState;
  expect_cases<S>(
      good, {
                {"NaN gamma", [](S& s) { s.gamma[2] = kNaN; }, Rejection::kNonFinite},
                {"gamma beyond the angle bound", [](S& s) { s.gamma[0] = 4.0; }, Rejection::kOutOfRange},
                {"NaN effectiveness", [](S& s) { s.effectiveness[1] = kNaN; }, Rejection::kNonFinite},
                {"effectiveness above 1", [](S& s) { s.effectiveness[3] = 1.5; }, Rejection::kOutOfRange},
                {"negative effectiveness", [](S& s) { s.effectiveness[4] = -0.1; }, Rejection::kOutOfRange},
                {"infinite fixed position", [](S& s) { s.fixed_position_rad[0] = HUGE_VAL; }, Rejection::kNonFinite},
                {"fixed position beyond the angle bound", [](S& s) { s.fixed_position_rad[1] = -5.0; },
                 Rejection::kOutOfRange},
                {"NaN sim time", [](S& s) { s.sim_time_s = kNaN; }, Rejection::kNonFinite},
                // The lineage the plant traces (r, v, u of the step).
                {"NaN lineage r", [](S& s) { s.r[0] = kNaN; }, Rejection::kNonFinite},
                {"lineage p_ref beyond the rate bound", [](S& s) { s.r[2] = 150.0; }, Rejection::kOutOfRange},
                {"infinite lineage v", [](S& s) { s.v[2] = -HUGE_VAL; }, Rejection::kNonFinite},
                {"lineage v beyond the acceleration bound", [](S& s) { s.v[1] = 2e4; }, Rejection::kOutOfRange},
                {"NaN lineage u", [](S& s) { s.u[3] = kNaN; }, Rejection::kNonFinite},
                {"lineage u beyond the angle bound", [](S& s) { s.u[4] = 3.5; }, Rejection::kOutOfRange},
            });
}

TEST(SampleValidation, AircraftStateAnglesAndRates) {
  bus::AircraftState good;
  good.x = {0.1, 0.0, 1.0, 0.0, 0.0};
  using S = bus::AircraftState;
  expect_cases<S>(good, {
                            {"NaN alpha", [](S& s) { s.x[0] = kNaN; }, Rejection::kNonFinite},
                            {"beta beyond the angle bound", [](S& s) { s.x[1] = 3.5; }, Rejection::kOutOfRange},
                            {"p beyond the rate bound", [](S& s) { s.x[2] = 150.0; }, Rejection::kOutOfRange},
                        });
}

TEST(SampleValidation, VirtualAndSurfaceCommands) {
  bus::VirtualCommand v;
  v.v = {1.0, -1.0, 0.5};
  using V = bus::VirtualCommand;
  expect_cases<V>(v,
                  {
                      {"NaN v", [](V& s) { s.v[1] = kNaN; }, Rejection::kNonFinite},
                      {"v beyond the acceleration bound", [](V& s) { s.v[0] = 2e4; }, Rejection::kOutOfRange},
                      {"NaN eta", [](V& s) { s.eta[2] = kNaN; }, Rejection::kNonFinite},
                      {"negative weight norm", [](V& s) { s.weight_norm = -1.0; }, Rejection::kOutOfRange},
                      {"NaN lineage r", [](V& s) { s.r[1] = kNaN; }, Rejection::kNonFinite},
                      {"lineage alpha_ref beyond the angle bound", [](V& s) { s.r[0] = 4.0; }, Rejection::kOutOfRange},
                  });
  bus::SurfaceCommand u;
  u.u = {0.1, 0.1, 0.0, 0.3, 0.0};
  using U = bus::SurfaceCommand;
  expect_cases<U>(u,
                  {
                      {"NaN u", [](U& s) { s.u[4] = kNaN; }, Rejection::kNonFinite},
                      {"u beyond the angle bound", [](U& s) { s.u[3] = -4.0; }, Rejection::kOutOfRange},
                      {"negative allocation error", [](U& s) { s.allocation_error = -0.1; }, Rejection::kOutOfRange},
                      {"infinite lineage r", [](U& s) { s.r[2] = HUGE_VAL; }, Rejection::kNonFinite},
                      {"NaN lineage v", [](U& s) { s.v[0] = kNaN; }, Rejection::kNonFinite},
                      {"lineage v beyond the acceleration bound", [](U& s) { s.v[2] = -3e4; }, Rejection::kOutOfRange},
                  });
}

// The IDL's enums, and the integers that hold one (a diagnosis' condition), are their enumerators.
TEST(SampleValidation, EnumsAndEnumeratorIntegersAreKnownOnes) {
  bus::SurfaceDiagnosis d = fcs::node::diagnosis_sample(0, 0.0, {}, -1);
  using D = bus::SurfaceDiagnosis;
  expect_cases<D>(
      d, {
             {"condition beyond SurfaceCondition", [](D& s) { s.condition[3] = 7; }, Rejection::kOutOfRange},
             {"confidence above 1", [](D& s) { s.confidence[0] = 1.5; }, Rejection::kOutOfRange},
             {"residual beyond the angle bound", [](D& s) { s.residual_rad[4] = -4.0; }, Rejection::kOutOfRange},
         });
  bus::Event e;
  using E = bus::Event;
  expect_cases<E>(e,
                  {
                      {"id beyond EventId", [](E& s) { s.id = static_cast<bus::EventId>(16); }, Rejection::kOutOfRange},
                      {"severity beyond EventSeverity", [](E& s) { s.severity = static_cast<bus::EventSeverity>(-1); },
                       Rejection::kOutOfRange},
                      {"NaN sim time", [](E& s) { s.sim_time_s = kNaN; }, Rejection::kNonFinite},
                  });
  const auto v = check_values(d, limits());
  EXPECT_FALSE(v.has_value());
  D bad = d;
  bad.condition[3] = 7;
  EXPECT_EQ(check_values(bad, limits())->why, "condition[3] = 7 is not one of SurfaceCondition");
}

// An event's condition is what its id says it carries: a topic (input events), a service (peer
// events), a surface condition (the FDIR's); every one of these a service raises passes.
TEST(EventCheck, TheConditionIsWhatTheEventIdCarries) {
  const auto event = [](fcs::EventId id, const std::string& condition, const std::string& surface = "") {
    fcs::node::EventRecord r;
    r.id = id;
    r.source = "plant";
    r.condition = condition;
    r.surface = surface.empty() ? -1 : fcs::surface_index(surface);
    bus::Event e = fcs::node::event_sample(r, 1);
    if (!surface.empty() && r.surface < 0) e.surface = surface;
    return e;
  };
  using fcs::EventId;
  using fcs::node::check_event;
  EXPECT_FALSE(check_event(event(EventId::kInputLost, bus::topic::kSurfaceCommand)));
  EXPECT_FALSE(check_event(event(EventId::kInputReturned, bus::topic::kAircraftState)));
  EXPECT_FALSE(check_event(event(EventId::kPeerLost, "allocator")));
  EXPECT_FALSE(check_event(event(EventId::kPeerReturned, "controller_standby")));
  EXPECT_FALSE(check_event(event(EventId::kFaultDetected, "stuck", "left_elevon")));
  EXPECT_FALSE(check_event(event(EventId::kFailsafeEntered, "")));
  for (const auto& [bad, why] : std::vector<std::pair<bus::Event, std::string>>{
           {event(EventId::kInputLost, "fcs/nothing"), "is not a topic of the bus table"},
           {event(EventId::kPeerLost, "stranger"), "is not a service of the run"},
           {event(EventId::kFaultDetected, "wobbly"), "is not a surface condition"},
           {event(EventId::kFaultDetected, "stuck", "canard"), "is not one of the five"},
       }) {
    const auto v = check_event(bad);
    ASSERT_TRUE(v.has_value()) << why;
    EXPECT_EQ(v->reason, Rejection::kOutOfRange);
    EXPECT_NE(v->why.find(why), std::string::npos) << v->why;
  }
}

// A string longer than its IDL bound makes the payload malformed: fastddsgen's reader would cut it.
TEST(StringBounds, AnOversizedStringIsAMalformedPayload) {
  bus::FaultCommand c;
  c.surface = "left_elevon";
  msg::FaultCommand m;
  fcs::dds::to_dds(c, m);
  msg::FaultCommandPubSubType plain_type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(plain_type.m_typeSize + 64);
  ASSERT_TRUE(plain_type.serialize(&m, &payload));
  EXPECT_TRUE(fcs::dds::strings_within_bounds<bus::FaultCommand>(payload.data, payload.length));
  // The same payload with the surface's length and text made 40 characters: beyond string<32>.
  std::vector<std::uint8_t> bytes(payload.data, payload.data + payload.length);
  const std::string long_name(40, 'x');
  std::vector<std::uint8_t> oversized(bytes.begin(), bytes.begin() + 4);
  const std::uint32_t len = static_cast<std::uint32_t>(long_name.size() + 1);
  for (int k = 0; k < 4; ++k) oversized.push_back(static_cast<std::uint8_t>(len >> (8 * k)));
  oversized.insert(oversized.end(), long_name.begin(), long_name.end());
  oversized.push_back(0);
  EXPECT_FALSE(fcs::dds::strings_within_bounds<bus::FaultCommand>(oversized.data(), oversized.size()));
  EXPECT_FALSE(fcs::dds::strings_within_bounds<bus::FaultCommand>(bytes.data(), 6)) << "too short to hold the string";
  EXPECT_TRUE(fcs::dds::strings_within_bounds<bus::AircraftState>(bytes.data(), 2)) << "a type without strings";
}

TEST(StepGate, OnceInOrderWithItsOwnTime) {
  const double dt = 0.001;
  fcs::node::StepGate lockstep(100, dt, true);
  ASSERT_FALSE(lockstep.check(0, fcs::step_time(0, dt)));
  lockstep.accept(0);
  EXPECT_EQ(lockstep.check(0, fcs::step_time(0, dt))->reason, Rejection::kDuplicate);
  EXPECT_EQ(lockstep.check(2, fcs::step_time(2, dt))->reason, Rejection::kOutOfSequence);
  EXPECT_EQ(lockstep.check(1, 0.0011)->reason, Rejection::kOutOfRange) << "a step must carry t_k";
  EXPECT_EQ(lockstep.check(100, fcs::step_time(100, dt))->reason, Rejection::kOutOfRange);
  ASSERT_FALSE(lockstep.check(1, fcs::step_time(1, dt)));
  lockstep.accept(1);
  EXPECT_EQ(lockstep.check(0, fcs::step_time(0, dt))->reason, Rejection::kStale);

  // A wrong time is a property of the sample: out_of_range whatever the stream's state, even for a
  // step that would otherwise be a duplicate, stale or out of sequence.
  EXPECT_EQ(lockstep.check(1, 0.0015)->reason, Rejection::kOutOfRange) << "duplicate step, wrong time";
  EXPECT_EQ(lockstep.check(0, 0.0005)->reason, Rejection::kOutOfRange) << "stale step, wrong time";
  EXPECT_EQ(lockstep.check(5, 0.0)->reason, Rejection::kOutOfRange) << "step ahead, wrong time";
  EXPECT_EQ(lockstep.check(-1, fcs::step_time(0, dt))->reason, Rejection::kOutOfRange) << "negative step";

  fcs::node::StepGate realtime(100, dt, false);
  realtime.accept(5);
  EXPECT_FALSE(realtime.check(9, fcs::step_time(9, dt))) << "realtime may skip steps";
  realtime.set_ceiling(7);
  EXPECT_EQ(realtime.check(9, fcs::step_time(9, dt))->reason, Rejection::kOutOfRange) << "no answer to a future state";
}

// A second publisher on a loop topic (SPEC §9): only the topic's producer, or an instance of it
// ("controller_standby"), may write it.
TEST(WriterCheck, OnlyTheTopicsProducer) {
  using fcs::bus::check_writer;
  namespace topic = fcs::bus::topic;
  struct Row {
    const char* topic;
    const char* participant;
    bool accepted;
  };
  const Row rows[] = {
      {topic::kAircraftState, "plant", true},         {topic::kAircraftState, "rogue", false},
      {topic::kAircraftState, "plantx", false},       {topic::kAircraftState, "", false},
      {topic::kReference, "guidance", true},          {topic::kReference, "controller", false},
      {topic::kVirtualCommand, "controller", true},   {topic::kVirtualCommand, "controller_standby", true},
      {topic::kVirtualCommand, "controllers", false}, {topic::kSurfaceCommand, "allocator", true},
      {topic::kSurfaceCommand, "plant", false},       {topic::kSurfaceState, "actuator_bank", true},
      {topic::kSurfaceState, "actuator", false},      {topic::kSurfaceState, "rogue-malformed", false},
  };
  for (const Row& r : rows) {
    const auto v = check_writer(r.topic, r.participant);
    EXPECT_EQ(!v.has_value(), r.accepted) << r.topic << " by '" << r.participant << "'";
    if (v) {
      EXPECT_EQ(v->reason, Rejection::kUnexpectedWriter);
      EXPECT_NE(v->why.find(r.participant), std::string::npos) << v->why;
    }
  }
  EXPECT_STREQ(fcs::bus::rejection_name(Rejection::kUnexpectedWriter), "unexpected_writer");
}

// The fuzz seeds the build makes from fuzz/seeds/<topic>.seed (build/fuzz-seeds/idl_<topic>/typical.bin)
// are real samples of today's types: each deserializes through the services' type support and
// passes the value checks, so the fuzzers start from valid samples, also after a field is added.
template <class PubSub>
typename PubSub::type seed_sample(const std::string& topic) {
  const std::string path = std::string(FCS_FUZZ_SEED_DIR) + "/idl_" + topic + "/typical.bin";
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << "cannot open " << path;
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  fcs::dds::CheckedPubSubType<PubSub> type;
  typename PubSub::type sample;
  EXPECT_TRUE(type.deserialize(&payload, &sample)) << path << " (" << bytes.size() << " bytes) does not deserialize";
  return sample;
}

TEST(FuzzSeeds, TypicalSamplesAreValidSamplesOfTheCurrentTypes) {
  const auto limits_ok = [](const auto& m, const char* topic) {
    typename fcs::dds::PlainOf<std::decay_t<decltype(m)>>::type s;
    fcs::dds::from_dds(m, s);
    const auto v = check_values(s, limits());
    EXPECT_FALSE(v.has_value()) << topic << ": " << (v ? v->why : "");
  };
  limits_ok(seed_sample<fcs::msg::AircraftStatePubSubType>("aircraft_state"), "aircraft_state");
  limits_ok(seed_sample<fcs::msg::ReferencePubSubType>("reference"), "reference");
  limits_ok(seed_sample<fcs::msg::VirtualCommandPubSubType>("virtual_command"), "virtual_command");
  limits_ok(seed_sample<fcs::msg::SurfaceCommandPubSubType>("surface_command"), "surface_command");
  const auto state = seed_sample<fcs::msg::SurfaceStatePubSubType>("surface_state");
  limits_ok(state, "surface_state");
  EXPECT_NE(state.u()[0], 0.0) << "the surface_state seed carries a lineage";
  const auto diagnosis = seed_sample<fcs::msg::SurfaceDiagnosisPubSubType>("surface_diagnosis");
  limits_ok(diagnosis, "surface_diagnosis");
  EXPECT_TRUE(diagnosis.parked()[2]) << "the surface_diagnosis seed has a parked surface";
  EXPECT_EQ(diagnosis.allocator_action(), 1);
  const auto event = seed_sample<fcs::msg::EventPubSubType>("event");
  limits_ok(event, "event");
  bus::Event e;
  fcs::dds::from_dds(event, e);
  EXPECT_FALSE(fcs::node::check_event(e).has_value());
  EXPECT_EQ(e.condition, "floating");
}

}  // namespace
