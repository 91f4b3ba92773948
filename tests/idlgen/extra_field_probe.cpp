// Built by test_extra_field.sh against what fcs-idlgen and fastddsgen generate from a copy of
// idl/fcs.idl with one more field at the end of SurfaceState (extra_probe_rad): the field is in the
// plain type and its field table with its unit, it crosses the DDS conversion and CDR bit for bit, the
// value checks cover it (finite, the angle limit its unit gives), it is watchable, and the IDL facts
// the dictionary lists have it.
#include "fcs/bus/types.hpp"
#include "fcs/dds/types.hpp"
#include "fcs/idl_cdr.hpp"
#include "fcs/idl_facts.hpp"
#include "fcs/node/fields.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace {

int failures = 0;
void expect(bool ok, const std::string& what) {
  if (!ok) {
    std::fprintf(stderr, "FAIL: %s\n", what.c_str());
    ++failures;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  using fcs::bus::SurfaceState;
  SurfaceState s;
  s.step = 7;
  s.sim_time_s = 0.007;
  s.effectiveness = {1, 1, 1, 1, 1};
  s.extra_probe_rad = 0.25;

  // The field table: the new leaf, last, with the unit its comment gives.
  const auto& fields = fcs::bus::fields<SurfaceState>();
  expect(std::string(fields.back().path) == "extra_probe_rad", "the field table ends with extra_probe_rad");
  expect(std::string(fields.back().unit) == "rad", "extra_probe_rad's unit is rad");
  expect(fields.back().value(s) == 0.25, "the field table reads its value");

  // DDS conversion and CDR, bit for bit.
  fcs::msg::SurfaceState m;
  fcs::dds::to_dds(s, m);
  fcs::msg::SurfaceStatePubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  expect(type.serialize(&m, &payload), "the sample serializes");
  fcs::msg::SurfaceState back_m;
  expect(type.deserialize(&payload, &back_m), "the sample deserializes");
  SurfaceState back;
  fcs::dds::from_dds(back_m, back);
  expect(back == s, "the sample crosses the bus unchanged");

  // The value checks: a NaN and an angle beyond the limit are rejected, naming the field.
  const fcs::bus::SampleLimits limits{3.14, 100.0, 1e4};
  expect(!fcs::bus::check_values(s, limits), "the sample passes its checks");
  SurfaceState nan = s;
  nan.extra_probe_rad = std::nan("");
  const auto v1 = fcs::bus::check_values(nan, limits);
  expect(v1 && v1->reason == fcs::bus::Rejection::kNonFinite && v1->why.find("extra_probe_rad") == 0,
         "a NaN extra_probe_rad is non_finite");
  SurfaceState wide = s;
  wide.extra_probe_rad = 4.0;
  const auto v2 = fcs::bus::check_values(wide, limits);
  expect(v2 && v2->reason == fcs::bus::Rejection::kOutOfRange,
         "extra_probe_rad beyond the angle limit is out_of_range");

  // Watchable by fdir's tables.
  const int i = fcs::node::watchable_field_index("fcs/surface_state", "extra_probe_rad");
  expect(i >= 0, "extra_probe_rad is watchable");
  if (i >= 0) {
    fcs::node::WatchedStep step;
    step.surface_state = &s;
    expect(fcs::node::watched_value(step, "fcs/surface_state", i) == 0.25, "a watch reads its value");
  }

  // The facts fcs_dictionary.json lists (from the IDL text the tools carry).
  std::ifstream in(argv[1]);
  std::stringstream text;
  text << in.rdbuf();
  const fcs::idl::Schema schema(text.str());
  const auto facts = fcs::idl::leaf_facts(schema, *schema.find("fcs::msg::SurfaceState"));
  expect(facts.back().path == "extra_probe_rad" && facts.back().unit == "rad", "the dictionary's facts list it");

  if (failures == 0) std::printf("extra_field_probe: extra_probe_rad carried, checked, watchable and listed\n");
  return failures == 0 ? 0 : 1;
}
