// fcs-idlgen: the per-topic layer, generated at build time from idl/fcs.idl and the bus table.
//   --bus DIR  fcs/bus/types.hpp + bus_types.cpp: the IDL's structs and enums as plain C++ (the samples
//              the nodes exchange; no DDS), each type's leaves as a field table (path, unit, value),
//              the value checks every received sample passes (finite, in its IDL range, enums known,
//              angles, rates and angular accelerations within the configured limits), and the bus
//              table's topics with their sample types.
//   --dds DIR  fcs/dds/types.hpp + dds_types.cpp: each plain type to and from fastddsgen's type (field
//              for field, so a value crosses the bus bit for bit), the fastddsgen type support of each,
//              and the string bounds of a serialized payload (fastddsgen's reader cuts an oversized
//              string silently; these catch it).
//   --seeds DIR --seeds-out DIR  each DIR/<topic>[.<name>].seed (a line "type fcs::msg::T", then
//              "leaf value" lines) as a CDR payload of T in DIR/idl_<topic>/<name or typical>.bin, the fuzzers'
//              starting samples; a leaf a seed does not name is zero (empty, the first enumerator), so the seeds follow
//              the IDL when a field is added.
//   --dump-seed TYPE FILE  a payload of TYPE (a fuzzer's input) printed as seed text.
// What a member's comment says (unit, range, enum) is read by fcs/idl_facts.hpp.
#include "fcs/bus/bus_table.hpp"
#include "fcs/idl_cdr.hpp"
#include "fcs/idl_facts.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

using fcs::idl::Kind;
using fcs::idl::LeafFacts;
using fcs::idl::Member;
using fcs::idl::Schema;
using fcs::idl::Type;

[[noreturn]] void fail(const std::string& why) {
  std::cerr << "fcs-idlgen: " << why << "\n";
  std::exit(1);
}

// A bound as error messages quote it.
std::string exact(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string short_name(const std::string& qualified) { return qualified.substr(qualified.rfind(':') + 1); }

const char* cpp_primitive(Kind k) {
  switch (k) {
    case Kind::Bool:
      return "bool";
    case Kind::Octet:
      return "std::uint8_t";
    case Kind::Char:
      return "char";
    case Kind::Int16:
      return "std::int16_t";
    case Kind::UInt16:
      return "std::uint16_t";
    case Kind::Int32:
      return "std::int32_t";
    case Kind::UInt32:
      return "std::uint32_t";
    case Kind::Int64:
      return "std::int64_t";
    case Kind::UInt64:
      return "std::uint64_t";
    case Kind::Float32:
      return "float";
    case Kind::Float64:
      return "double";
    case Kind::String:
      return "std::string";
    case Kind::Enum:
    case Kind::Struct:
      break;
  }
  return nullptr;
}

std::string element_type(const Type& t) {
  if (t.kind == Kind::Enum || t.kind == Kind::Struct) return short_name(t.name);
  return cpp_primitive(t.kind);
}

std::string member_type(const Member& m) {
  std::string t = element_type(*m.type);
  for (std::size_t d = m.dims.size(); d-- > 0;) t = "std::array<" + t + ", " + std::to_string(m.dims[d]) + ">";
  return t;
}

// The C++ expression of a leaf of `var`: "x[2]" -> "var.x[2]".
std::string access(const std::string& var, const std::string& path) { return var + "." + path; }

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string number_literal(double v) {
  if (std::isinf(v)) return v > 0 ? "HUGE_VAL" : "-HUGE_VAL";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

// "rad" -> the SampleLimits member that bounds it; "" for units without a plausibility limit.
std::string limit_of_unit(const std::string& unit) {
  if (unit == "rad") return "angle_abs_max_rad";
  if (unit == "rad/s") return "rate_abs_max_rad_s";
  if (unit == "rad/s^2") return "angular_acceleration_abs_max_rad_s2";
  return "";
}

bool is_float(Kind k) { return k == Kind::Float32 || k == Kind::Float64; }
bool is_integer(Kind k) {
  return k == Kind::Octet || k == Kind::Int16 || k == Kind::UInt16 || k == Kind::Int32 || k == Kind::UInt32 ||
         k == Kind::Int64 || k == Kind::UInt64;
}

const char* field_kind(const LeafFacts& f) {
  if (f.kind == Kind::Enum) return "FieldKind::kEnum";
  if (f.kind == Kind::Bool) return "FieldKind::kBool";
  if (f.kind == Kind::String) return "FieldKind::kString";
  if (is_float(f.kind)) return "FieldKind::kFloat";
  return "FieldKind::kInteger";
}

std::string value_expression(const LeafFacts& f, const std::string& e) {
  switch (f.kind) {
    case Kind::Bool:
      return "(" + e + " ? 1.0 : 0.0)";
    case Kind::Enum:
      return "static_cast<double>(static_cast<std::int32_t>(" + e + "))";
    case Kind::String:
      return "std::nan(\"\")";
    default:
      return "static_cast<double>(" + e + ")";
  }
}

struct Model {
  Schema schema;
  std::vector<const Type*> enums;
  std::vector<const Type*> structs;
  std::map<const Type*, std::vector<LeafFacts>> leaves;
  std::string idl_name;
  explicit Model(const std::string& text, std::string name) : schema(text), idl_name(std::move(name)) {
    std::set<std::string> names;
    for (const Type* t : schema.defined()) {
      if (!names.insert(short_name(t->name)).second) fail("two IDL types are named " + short_name(t->name));
      (t->kind == Kind::Enum ? enums : structs).push_back(t);
      if (t->kind == Kind::Struct) {
        try {
          leaves[t] = fcs::idl::leaf_facts(schema, *t);
        } catch (const fcs::idl::IdlError& e) {
          fail(idl_name + ": " + t->name + ": " + e.what());
        }
        for (const Member& m : t->members) {
          if (m.type->kind == Kind::Struct && !m.dims.empty())
            fail(t->name + "." + m.name + ": arrays of structs are not supported");
        }
      }
    }
  }
};

std::string header_note(const Model& m) {
  return "// Generated by fcs-idlgen from " + m.idl_name + " and the bus table (fcs/bus/bus_table.hpp): do not edit.\n";
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  // Unchanged output keeps its timestamp, so that what includes it is not rebuilt.
  std::ifstream in(path, std::ios::binary);
  if (in) {
    std::stringstream old;
    old << in.rdbuf();
    if (old.str() == text) return;
  }
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) fail("cannot write " + path.string());
}

// ------------------------------------------------------------------------ fcs/bus/types.hpp

std::string bus_header(const Model& m) {
  std::ostringstream h;
  h << header_note(m)
    << R"(// The IDL's types as plain C++ (what the nodes exchange), their fields, their value checks and the
// bus table's topics with their sample types. Numbers are zero, strings empty and enums their first
// enumerator until set.
#pragma once

#include "fcs/bus/verdict.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fcs::bus {

)";
  for (const Type* e : m.enums) {
    const std::string n = short_name(e->name);
    h << "enum class " << n << " : std::int32_t {";
    for (std::size_t i = 0; i < e->enumerators.size(); ++i) h << (i ? ", " : " ") << e->enumerators[i];
    h << " };\n";
    h << "inline constexpr int k" << n << "Count = " << e->enumerators.size() << ";\n";
    h << "const char* enumerator_name(" << n << " v);  // \"" << e->enumerators.front()
      << "\", ...; \"\" when unknown\n";
    h << "std::optional<" << n << "> " << n << "_from_name(std::string_view enumerator);\n\n";
  }
  for (const Type* s : m.structs) {
    const std::string n = short_name(s->name);
    h << "struct " << n << " {\n";
    h << "  static constexpr const char* kIdlName = " << quoted(s->name) << ";\n";
    for (const Member& mem : s->members) {
      h << "  " << member_type(mem) << " " << mem.name << "{};";
      if (!mem.comment.empty()) h << "  // " << mem.comment;
      h << "\n";
    }
    h << "};\n";
    // Member-wise equality: the bit-for-bit comparisons tests make of samples.
    h << "inline bool operator==(const " << n << "& a, const " << n << "& b) {\n  return ";
    for (std::size_t i = 0; i < s->members.size(); ++i)
      h << (i ? " &&\n         " : "") << "a." << s->members[i].name << " == b." << s->members[i].name;
    h << ";\n}\ninline bool operator!=(const " << n << "& a, const " << n << "& b) { return !(a == b); }\n\n";
  }
  h << R"(// One leaf of a type, in serialization order: "x[2]", "loop.last_step".
enum class FieldKind { kFloat, kInteger, kBool, kEnum, kString };
template <class T>
struct Field {
  const char* path;
  FieldKind kind;
  const char* unit;                // "rad", "" for none (idl/fcs.idl's comments)
  double (*value)(const T& sample);  // the leaf as a number: bool 0/1, an enum its index, a string NaN
};
template <class T>
const std::vector<Field<T>>& fields();

// The plausibility bounds of config/services.yaml `sample_limits`, by unit.
struct SampleLimits {
  double angle_abs_max_rad = 0.0;                    // every member in rad
  double rate_abs_max_rad_s = 0.0;                   // in rad/s
  double angular_acceleration_abs_max_rad_s2 = 0.0;  // in rad/s^2
};

// Every number finite, inside its IDL range and its unit's limit; every enum (and integer holding
// an enumerator) one of its enumerators. The first violation, naming the leaf.
)";
  for (const Type* s : m.structs)
    h << "std::optional<Verdict> check_values(const " << short_name(s->name) << "& s, const SampleLimits& limits);\n";
  h << R"(
// A sample type of the bus (a topic's type, in the call below).
template <class T>
struct Tag {
  using type = T;
};

// The bus table's topics with their sample types: f(topic name, Tag<Sample>{}) for each.
template <class F>
void for_each_topic(F&& f) {
)";
  for (const fcs::bus::TopicInfo& t : fcs::bus::bus_table()) {
    const Type* type = m.schema.find(t.type);
    if (type == nullptr || type->kind != Kind::Struct)
      fail("the bus table's topic " + std::string(t.name) + " has type " + t.type + ", which " + m.idl_name +
           " does not define");
    h << "  f(" << quoted(t.name) << ", Tag<" << short_name(type->name) << ">{});\n";
  }
  h << R"(}
// f(Tag<Sample>{}) for the topic named `topic`; false when the bus table has none of that name.
template <class F>
bool with_topic_type(std::string_view topic, F&& f) {
  bool found = false;
  for_each_topic([&](const char* name, auto tag) {
    if (!found && topic == name) {
      found = true;
      f(tag);
    }
  });
  return found;
}

}  // namespace fcs::bus
)";
  return h.str();
}

// The leaves of one member (all entries of an array), and whether they share their facts.
struct MemberLeaves {
  std::vector<const LeafFacts*> leaves;
  bool uniform = true;
};

std::vector<MemberLeaves> by_member(const std::vector<LeafFacts>& leaves) {
  std::vector<MemberLeaves> out;
  for (const LeafFacts& f : leaves) {
    if (out.empty() || out.back().leaves.front()->member_path != f.member_path) out.push_back({});
    MemberLeaves& m = out.back();
    if (!m.leaves.empty()) {
      const LeafFacts& first = *m.leaves.front();
      const bool same_range =
          first.range.has_value() == f.range.has_value() &&
          (!f.range || (first.range->min == f.range->min && first.range->max == f.range->max &&
                        first.range->min_open == f.range->min_open && first.range->max_open == f.range->max_open));
      m.uniform = m.uniform && first.unit == f.unit && same_range && first.enum_type == f.enum_type;
    }
    m.leaves.push_back(&f);
  }
  return out;
}

// One check, over an array member's entries in a loop when they share their facts, else per entry.
// `test` is the condition that fails the check on expression `e`; `why` the message after "path = ".
void emit_check(const MemberLeaves& m, const std::string& test_of_e, const std::string& rejection,
                const std::string& why_of_e, std::ostringstream& c) {
  const LeafFacts& first = *m.leaves.front();
  const auto replace_e = [](std::string text, const std::string& e) {
    for (std::size_t at = text.find("$e"); at != std::string::npos; at = text.find("$e", at + e.size()))
      text.replace(at, 2, e);
    return text;
  };
  if (first.array && m.uniform && m.leaves.size() > 1) {
    const std::string e = access("s", first.member_path) + "[i]";
    c << "  for (std::size_t i = 0; i < " << m.leaves.size() << "; ++i) {\n    if (" << replace_e(test_of_e, e)
      << ")\n      return Verdict{" << rejection << ", " << quoted(first.member_path + "[")
      << " + std::to_string(i) + \"] = \" + " << replace_e(why_of_e, e) << "};\n  }\n";
    return;
  }
  for (const LeafFacts* f : m.leaves) {
    const std::string e = access("s", f->path);
    c << "  if (" << replace_e(test_of_e, e) << ")\n    return Verdict{" << rejection << ", std::string("
      << quoted(f->path + " = ") << ") + " << replace_e(why_of_e, e) << "};\n";
  }
}

void checks_of(const Model& m, const Type& s, std::ostringstream& c) {
  const std::string n = short_name(s.name);
  c << "std::optional<Verdict> check_values(const " << n << "& s, const SampleLimits& limits) {\n";
  bool uses_limits = false;
  const std::vector<MemberLeaves> members = by_member(m.leaves.at(&s));
  // Non-finite first, whatever else is wrong: a NaN is reported as such.
  for (const MemberLeaves& ml : members) {
    if (is_float(ml.leaves.front()->kind))
      emit_check(ml, "!std::isfinite($e)", "Rejection::kNonFinite", "exact_number($e)", c);
  }
  for (const MemberLeaves& ml : members) {
    const LeafFacts& f = *ml.leaves.front();
    if (!(is_float(f.kind) || is_integer(f.kind) || f.kind == Kind::Enum)) continue;
    if (f.range && f.kind != Kind::Enum) {
      // Per entry when entries differ: each with its own range (emit_check uses the first's otherwise).
      for (const MemberLeaves& one : ml.uniform ? std::vector<MemberLeaves>{ml} : std::vector<MemberLeaves>{}) {
        const fcs::idl::Range& r = *f.range;
        const std::string v = "static_cast<double>($e)";
        const std::string test = "!(" + v + (r.min_open ? " > " : " >= ") + number_literal(r.min) + " && " + v +
                                 (r.max_open ? " < " : " <= ") + number_literal(r.max) + ")";
        const std::string range_text = std::string(" outside ") + (r.min_open ? "(" : "[") +
                                       (std::isinf(r.min) ? "-inf" : exact(r.min)) + ", " +
                                       (std::isinf(r.max) ? "inf" : exact(r.max)) + (r.max_open ? ")" : "]");
        emit_check(one, test, "Rejection::kOutOfRange", "exact_number(" + v + ") + " + quoted(range_text), c);
      }
      if (!ml.uniform) fail(s.name + "." + f.member_path + ": a range must hold for every entry of the array");
    }
    const std::string limit = limit_of_unit(f.unit);
    if (is_float(f.kind)) {
      for (const LeafFacts* leaf : ml.leaves) {
        if (limit_of_unit(leaf->unit).empty()) continue;
        uses_limits = true;
      }
      if (ml.uniform && !limit.empty()) {
        emit_check(ml, "std::abs($e) > limits." + limit, "Rejection::kOutOfRange",
                   "exact_number($e) + \" beyond +-\" + exact_number(limits." + limit + ") + \" (sample_limits." +
                       limit + ")\"",
                   c);
      } else if (!ml.uniform) {
        for (const LeafFacts* leaf : ml.leaves) {
          const std::string l = limit_of_unit(leaf->unit);
          if (l.empty()) continue;
          MemberLeaves single{{leaf}, true};
          emit_check(
              single, "std::abs($e) > limits." + l, "Rejection::kOutOfRange",
              "exact_number($e) + \" beyond +-\" + exact_number(limits." + l + ") + \" (sample_limits." + l + ")\"", c);
        }
      }
    }
    if (f.enum_type != nullptr) {
      const std::string count = std::to_string(f.enum_type->enumerators.size());
      const bool is_unsigned =
          f.kind == Kind::Octet || f.kind == Kind::UInt16 || f.kind == Kind::UInt32 || f.kind == Kind::UInt64;
      const std::string v = f.kind == Kind::Enum ? "static_cast<std::int64_t>(static_cast<std::int32_t>($e))"
                            : is_unsigned        ? "static_cast<std::uint64_t>($e)"
                                                 : "static_cast<std::int64_t>($e)";
      const std::string test = is_unsigned ? v + " >= " + count + "u" : v + " < 0 || " + v + " >= " + count;
      emit_check(ml, test, "Rejection::kOutOfRange",
                 "std::to_string(" + v + ") + " + quoted(" is not one of " + short_name(f.enum_type->name)), c);
    }
  }
  if (!uses_limits) c << "  (void)limits;\n";
  c << "  return std::nullopt;\n}\n\n";
}

std::string bus_source(const Model& m) {
  std::ostringstream c;
  c << header_note(m) << R"(#include "fcs/bus/types.hpp"

#include <cmath>

namespace fcs::bus {

)";
  for (const Type* e : m.enums) {
    const std::string n = short_name(e->name);
    c << "const char* enumerator_name(" << n << " v) {\n  switch (v) {\n";
    for (const std::string& x : e->enumerators)
      c << "    case " << n << "::" << x << ":\n      return " << quoted(x) << ";\n";
    c << "  }\n  return \"\";\n}\n\n";
    c << "std::optional<" << n << "> " << n << "_from_name(std::string_view enumerator) {\n";
    for (const std::string& x : e->enumerators)
      c << "  if (enumerator == " << quoted(x) << ") return " << n << "::" << x << ";\n";
    c << "  return std::nullopt;\n}\n\n";
  }
  for (const Type* s : m.structs) {
    const std::string n = short_name(s->name);
    c << "template <>\nconst std::vector<Field<" << n << ">>& fields<" << n
      << ">() {\n  static const std::vector<Field<" << n << ">> all = {\n";
    for (const LeafFacts& f : m.leaves.at(s)) {
      c << "      {" << quoted(f.path) << ", " << field_kind(f) << ", " << quoted(f.unit) << ", [](const " << n
        << (f.kind == Kind::String ? "&" : "& s") << ") { return " << value_expression(f, access("s", f.path))
        << "; }},\n";
    }
    c << "  };\n  return all;\n}\n\n";
  }
  for (const Type* s : m.structs) checks_of(m, *s, c);
  c << "}  // namespace fcs::bus\n";
  return c.str();
}

// ------------------------------------------------------------------------ fcs/dds/types.hpp

std::string dds_header(const Model& m) {
  std::ostringstream h;
  h << header_note(m) << R"(// The plain types (fcs/bus/types.hpp) to and from fastddsgen's (fcs::msg), field for field.
#pragma once

#include "fcs/bus/types.hpp"
#include "fcs/idl/fcsPubSubTypes.h"

#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string_view>

namespace fcs::dds {

// The fastddsgen type of a plain type (Msg), its type support (PubSub), and back (PlainOf).
template <class T>
struct DdsType;
template <class Msg>
struct PlainOf;
)";
  for (const Type* s : m.structs) {
    const std::string n = short_name(s->name);
    h << "template <>\nstruct DdsType<bus::" << n << "> {\n  using Msg = msg::" << n << ";\n  using PubSub = msg::" << n
      << "PubSubType;\n};\n";
    h << "template <>\nstruct PlainOf<msg::" << n << "> {\n  using type = bus::" << n << ";\n};\n";
  }
  h << "\n";
  for (const Type* s : m.structs) {
    const std::string n = short_name(s->name);
    h << "void to_dds(const bus::" << n << "& s, msg::" << n << "& d);  // bounded strings are cut to their bound\n";
    h << "void from_dds(const msg::" << n << "& d, bus::" << n << "& s);\n";
  }
  h << R"(
// Whether every string of a serialized sample (encapsulation header included) keeps within its IDL
// bound; types without strings: true. False also for a payload too short to hold them.
template <class T>
bool strings_within_bounds(const std::uint8_t* data, std::size_t size);
// The fastddsgen type support of the IDL type `idl_name` ("fcs::msg::AircraftState"); null if none.
std::unique_ptr<eprosima::fastdds::dds::TopicDataType> generated_type_named(std::string_view idl_name);

}  // namespace fcs::dds
)";
  return h.str();
}

// Conversion statements of one member, recursing into nested structs.
void convert_member(const Member& mem, const std::string& from, const std::string& to, bool to_dds,
                    std::ostringstream& c, const std::string& indent) {
  const Type& t = *mem.type;
  const std::string src = from + (to_dds ? "." + mem.name : "." + mem.name + "()");
  const std::string dst = to + (to_dds ? "." + mem.name + "()" : "." + mem.name);
  if (t.kind == Kind::Struct) {
    for (const Member& sub : t.members) convert_member(sub, src, dst, to_dds, c, indent);
    return;
  }
  if (!mem.dims.empty() && mem.dims.size() > 1) fail(mem.name + ": multi-dimensional arrays are not supported");
  if (t.kind == Kind::Enum) {
    const std::string target = to_dds ? "msg::" + short_name(t.name) : "bus::" + short_name(t.name);
    if (mem.dims.empty()) {
      c << indent << dst << " = static_cast<" << target << ">(static_cast<std::int32_t>(" << src << "));\n";
    } else {
      c << indent << "for (std::size_t i = 0; i < " << mem.dims[0] << "; ++i) " << dst << "[i] = static_cast<" << target
        << ">(static_cast<std::int32_t>(" << src << "[i]));\n";
    }
    return;
  }
  if (t.kind == Kind::String) {
    if (!mem.dims.empty()) fail(mem.name + ": arrays of strings are not supported");
    if (to_dds) {
      const std::string cut = mem.string_bound > 0 ? ".substr(0, " + std::to_string(mem.string_bound) + ")" : "";
      c << indent << dst << " = " << src << cut << ";\n";
    } else {
      c << indent << dst << " = " << src << (mem.string_bound > 0 ? ".to_string()" : "") << ";\n";
    }
    return;
  }
  c << indent << dst << " = " << src << ";\n";
}

// The CDR walk of a type: skip every primitive by its size (XCDR1: aligned to its size from the end of
// the encapsulation header), read every string's length against its bound.
void walk(const Type& t, std::ostringstream& c) {
  for (const Member& mem : t.members) {
    std::size_t count = 1;
    for (std::uint32_t d : mem.dims) count *= d;
    const Type& e = *mem.type;
    if (e.kind == Kind::Struct) {
      for (std::size_t k = 0; k < count; ++k) walk(e, c);
      continue;
    }
    if (e.kind == Kind::String) {
      c << "  if (!r.string(" << mem.string_bound << ")) return false;  // " << mem.name << "\n";
      continue;
    }
    std::size_t size = 0;
    switch (e.kind) {
      case Kind::Bool:
      case Kind::Octet:
      case Kind::Char:
        size = 1;
        break;
      case Kind::Int16:
      case Kind::UInt16:
        size = 2;
        break;
      case Kind::Int32:
      case Kind::UInt32:
      case Kind::Float32:
      case Kind::Enum:
        size = 4;
        break;
      default:
        size = 8;
    }
    c << "  r.skip(" << size << ", " << count << ");  // " << mem.name << "\n";
  }
}

bool has_strings(const Type& t) {
  for (const Member& mem : t.members) {
    if (mem.type->kind == Kind::String) return true;
    if (mem.type->kind == Kind::Struct && has_strings(*mem.type)) return true;
  }
  return false;
}

std::string dds_source(const Model& m) {
  std::ostringstream c;
  c << header_note(m) << R"(#include "fcs/dds/types.hpp"

#include <cstring>

namespace fcs::dds {

namespace {

// Reads a serialized payload's strings (4-byte length with the NUL, then the bytes) and skips the rest.
class BoundedReader {
 public:
  BoundedReader(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {
    if (n_ < 4 || data[0] != 0x00 || data[1] > 0x01) ok_ = false;
    little_ = n_ >= 2 && data[1] == 0x01;
    pos_ = 4;
  }
  void skip(std::size_t size, std::size_t count) {
    for (std::size_t k = 0; k < count && ok_; ++k) {
      align(size);
      pos_ += size;
      ok_ = pos_ <= n_;
    }
  }
  bool string(std::uint32_t bound) {
    align(4);
    if (!ok_ || pos_ + 4 > n_) return ok_ = false;
    std::uint32_t len = 0;
    for (std::size_t k = 0; k < 4; ++k) len |= std::uint32_t{p_[pos_ + (little_ ? k : 3 - k)]} << (8 * k);
    pos_ += 4;
    if (len > n_ - pos_) return ok_ = false;
    pos_ += len;
    // len counts the terminating NUL.
    return bound == 0 || len <= bound + 1;
  }
  bool ok() const { return ok_; }

 private:
  void align(std::size_t size) { pos_ = 4 + (pos_ - 4 + size - 1) / size * size; }
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
  bool little_ = true;
  bool ok_ = true;
};

}  // namespace

)";
  for (const Type* s : m.structs) {
    const std::string n = short_name(s->name);
    c << "void to_dds(const bus::" << n << "& s, msg::" << n << "& d) {\n";
    for (const Member& mem : s->members) convert_member(mem, "s", "d", true, c, "  ");
    c << "}\n\n";
    c << "void from_dds(const msg::" << n << "& d, bus::" << n << "& s) {\n";
    for (const Member& mem : s->members) convert_member(mem, "d", "s", false, c, "  ");
    c << "}\n\n";
  }
  for (const Type* s : m.structs) {
    const std::string n = short_name(s->name);
    c << "template <>\nbool strings_within_bounds<bus::" << n << ">(const std::uint8_t* data, std::size_t size) {\n";
    if (!has_strings(*s)) {
      c << "  (void)data;\n  (void)size;\n  return true;\n}\n\n";
      continue;
    }
    c << "  BoundedReader r(data, size);\n";
    walk(*s, c);
    c << "  return r.ok();\n}\n\n";
  }
  c << "std::unique_ptr<eprosima::fastdds::dds::TopicDataType> generated_type_named(std::string_view idl_name) {\n";
  for (const Type* s : m.structs) {
    const std::string n = short_name(s->name);
    c << "  if (idl_name == " << quoted(s->name) << ") return std::make_unique<msg::" << n << "PubSubType>();\n";
  }
  c << "  return nullptr;\n}\n\n}  // namespace fcs::dds\n";
  return c.str();
}

// ---- fuzz seeds

std::string seed_text(const Type& root, const std::vector<fcs::idl::Value>& values) {
  const auto leaves = fcs::idl::flatten(root);
  std::ostringstream o;
  o << "type " << root.name << "\n";
  for (std::size_t k = 0; k < leaves.size(); ++k) {
    const auto& v = values[k];
    o << leaves[k].path << " ";
    switch (v.kind) {
      case Kind::Bool:
        o << (v.b ? "true" : "false");
        break;
      case Kind::Float32:
      case Kind::Float64:
        o << exact(v.f);
        break;
      case Kind::Int16:
      case Kind::Int32:
      case Kind::Int64:
        o << v.i;
        break;
      case Kind::String:
      case Kind::Enum:
        o << v.s;
        break;
      default:
        o << v.u;
    }
    o << "\n";
  }
  return o.str();
}

// A seed file's values, one per leaf of its type; fails naming the file and line of a bad one.
std::vector<std::uint8_t> seed_payload(const Schema& schema, const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) fail("cannot open " + file.string());
  std::string line;
  const Type* root = nullptr;
  std::vector<fcs::idl::Leaf> leaves;
  std::vector<fcs::idl::Value> values;
  int n = 0;
  const auto where = [&] { return file.string() + ":" + std::to_string(n) + ": "; };
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    const auto space = line.find(' ');
    const std::string key = line.substr(0, space);
    const std::string text = space == std::string::npos ? "" : line.substr(space + 1);
    if (root == nullptr) {
      if (key != "type") fail(where() + "expected 'type fcs::msg::T' first");
      root = schema.find(text);
      if (root == nullptr || root->kind != Kind::Struct) fail(where() + "no struct " + text + " in the IDL");
      leaves = fcs::idl::flatten(*root);
      values.resize(leaves.size());
      for (std::size_t k = 0; k < leaves.size(); ++k) {
        values[k].kind = leaves[k].kind;
        if (leaves[k].enum_type) values[k].s = leaves[k].enum_type->enumerators.at(0);
      }
      continue;
    }
    std::size_t k = 0;
    while (k < leaves.size() && leaves[k].path != key) ++k;
    if (k == leaves.size()) fail(where() + "no leaf " + key + " in " + root->name);
    auto& v = values[k];
    char* end = nullptr;
    switch (v.kind) {
      case Kind::Bool:
        if (text != "true" && text != "false") fail(where() + key + ": expected true or false, not '" + text + "'");
        v.b = text == "true";
        continue;
      case Kind::Float32:
      case Kind::Float64:
        v.f = std::strtod(text.c_str(), &end);
        break;
      case Kind::Int16:
      case Kind::Int32:
      case Kind::Int64:
        v.i = std::strtoll(text.c_str(), &end, 10);
        break;
      case Kind::String:
      case Kind::Enum:
        v.s = text;
        continue;
      default:
        v.u = std::strtoull(text.c_str(), &end, 10);
    }
    if (text.empty() || end == nullptr || *end != '\0') fail(where() + key + ": not a number: '" + text + "'");
  }
  if (root == nullptr) fail(file.string() + ": empty (expected 'type fcs::msg::T' first)");
  try {
    return fcs::idl::encode(*root, values);
  } catch (const fcs::idl::IdlError& e) {
    fail(file.string() + ": " + e.what());
  }
}

void write_seeds(const Schema& schema, const std::filesystem::path& in, const std::filesystem::path& out) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(in))
    if (e.path().extension() == ".seed") files.push_back(e.path());
  if (files.empty()) fail("no .seed file in " + in.string());
  for (const auto& f : files) {
    const auto bytes = seed_payload(schema, f);
    const std::string stem = f.stem().string();  // <topic> (typical.bin) or <topic>.<name> (<name>.bin)
    const auto dot = stem.find('.');
    const std::string name = dot == std::string::npos ? "typical" : stem.substr(dot + 1);
    const auto path = out / ("idl_" + stem.substr(0, dot)) / (name + ".bin");
    std::filesystem::create_directories(path.parent_path());
    std::ofstream o(path, std::ios::binary);
    o.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    if (!o) fail("cannot write " + path.string());
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string idl, bus_dir, dds_dir, seeds_in, seeds_out, dump_type, dump_file;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) fail(a + " needs a value");
      return argv[++i];
    };
    if (a == "--idl") {
      idl = value();
    } else if (a == "--bus") {
      bus_dir = value();
    } else if (a == "--dds") {
      dds_dir = value();
    } else if (a == "--seeds") {
      seeds_in = value();
    } else if (a == "--seeds-out") {
      seeds_out = value();
    } else if (a == "--dump-seed") {
      dump_type = value();
      dump_file = value();
    } else {
      fail("unknown option " + a +
           " (usage: fcs-idlgen --idl FILE [--bus DIR] [--dds DIR] [--seeds DIR --seeds-out DIR] [--dump-seed TYPE "
           "FILE])");
    }
  }
  if (idl.empty()) fail("--idl FILE is required");
  if (seeds_in.empty() != seeds_out.empty()) fail("--seeds and --seeds-out go together");
  std::ifstream in(idl);
  if (!in) fail("cannot open " + idl);
  std::stringstream text;
  text << in.rdbuf();
  try {
    if (!seeds_in.empty() || !dump_type.empty()) {
      const Schema schema(text.str());
      if (!seeds_in.empty()) write_seeds(schema, seeds_in, seeds_out);
      if (!dump_type.empty()) {
        const Type* root = schema.find(dump_type);
        if (root == nullptr || root->kind != Kind::Struct) fail("no struct " + dump_type + " in " + idl);
        std::ifstream f(dump_file, std::ios::binary);
        if (!f) fail("cannot open " + dump_file);
        const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
        std::vector<fcs::idl::Value> values;
        if (!fcs::idl::decode(*root, bytes.data(), bytes.size(), values))
          fail(dump_file + ": not a CDR payload of " + dump_type);
        std::cout << seed_text(*root, values);
      }
    }
    if (bus_dir.empty() && dds_dir.empty()) return 0;
    const Model m(text.str(), std::filesystem::path(idl).filename().string());
    if (!bus_dir.empty()) {
      write_file(std::filesystem::path(bus_dir) / "fcs/bus/types.hpp", bus_header(m));
      write_file(std::filesystem::path(bus_dir) / "bus_types.cpp", bus_source(m));
    }
    if (!dds_dir.empty()) {
      write_file(std::filesystem::path(dds_dir) / "fcs/dds/types.hpp", dds_header(m));
      write_file(std::filesystem::path(dds_dir) / "dds_types.cpp", dds_source(m));
    }
  } catch (const fcs::idl::IdlError& e) {
    fail(idl + ": " + e.what());
  }
  return 0;
}
