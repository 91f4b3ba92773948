// What idl/fcs.idl says of each leaf of a type beyond its wire type, read from the member's comment
// by the convention the IDL's header states: the unit in parentheses at the end ("(rad)", "(-)"), or
// per entry for an array whose comment starts "[alpha rad, beta rad, p rad/s]"; a value range
// "in [lo, hi]" (a parenthesis for an open end, "inf" for none); an integer member that holds an
// enumerator names the enum type. Without a unit in the comment, the unit the member's name announces
// (`fixed_position_rad`). The dictionary, the generated value checks and the watchable fields read
// these, so the IDL is the one home of every field's unit and range.
#pragma once

#include "fcs/idl_cdr.hpp"

#include <optional>
#include <string>
#include <vector>

namespace fcs::idl {

struct Range {
  double min = 0.0;
  double max = 0.0;
  bool min_open = false;  // "(lo, ...": lo itself is outside
  bool max_open = false;  // "..., hi)"
  bool contains(double v) const { return (min_open ? v > min : v >= min) && (max_open ? v < max : v <= max); }
};

struct LeafFacts {
  std::string path;                 // "x[2]", "loop.last_step"
  std::string member_path;          // the path of its member without the index: "x", "loop.last_step"
  std::size_t index = 0;            // entry within an array member (0 for a scalar)
  bool array = false;               // the member is an array
  Kind kind = Kind::Float64;        // the wire kind
  const Type* enum_type = nullptr;  // Kind::Enum: the enum; an integer holding an enumerator: that enum
  std::string unit;                 // "rad", "rad/s", "" for none
  std::optional<Range> range;       // the values it may take, when the comment states them
  std::uint32_t string_bound = 0;
  bool key = false;
  std::string meaning;  // the member's comment
};

// The leaves of `root` in serialization order, with their facts. Throws IdlError for a comment
// whose range does not read ("in [0, x]").
std::vector<LeafFacts> leaf_facts(const Schema& schema, const Type& root);

// The enum an integer member's comment names (a whole word equal to an enum type's unqualified name).
const Type* enum_named_in(const Schema& schema, const std::string& comment);

}  // namespace fcs::idl
