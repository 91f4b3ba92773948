// The schema recorded in an MCAP file (OMG IDL text, encoding "omgidl") read back: a parser for
// the IDL subset FCS uses (modules, structs, enums, typedefs, fixed arrays, bounded strings,
// annotations, comments) and an XCDR1 decoder (what Fast DDS 2.x writes: 4-byte encapsulation,
// primitives aligned to their size, little or big endian). fcs-export decodes every payload with
// the IDL that was recorded with it, so a recording stays exportable after idl/fcs.idl changes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace fcs::idl {

class IdlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Kind {
  Bool,
  Octet,
  Char,
  Int16,
  UInt16,
  Int32,
  UInt32,
  Int64,
  UInt64,
  Float32,
  Float64,
  String,
  Enum,
  Struct
};

struct Type;

struct Member {
  std::string name;
  const Type* type = nullptr;
  std::vector<std::uint32_t> dims;  // fixed array dimensions, outermost first
  std::uint32_t string_bound = 0;   // string<N>: N; 0: unbounded (or not a string)
  bool key = false;                 // @key
  std::string comment;              // the member's trailing // comment (and its aligned continuation lines)
};

struct Type {
  Kind kind = Kind::Struct;
  std::string name;                      // fully qualified ("fcs::msg::AircraftState"), or the primitive's
  std::vector<Member> members;           // Struct
  std::vector<std::string> enumerators;  // Enum
};

// One leaf of a flattened struct: "x[2]", "loop.steps_processed".
struct Leaf {
  std::string path;
  Kind kind;
  const Type* enum_type = nullptr;
};

// A decoded leaf value.
struct Value {
  Kind kind = Kind::Float64;
  double f = 0.0;
  std::int64_t i = 0;
  std::uint64_t u = 0;
  bool b = false;
  std::string s;  // strings; enumerator name for enums
};

class Schema {
 public:
  // Parses IDL text. Throws IdlError naming the line and what was expected.
  explicit Schema(const std::string& text);
  // The type named `qualified` ("fcs::msg::AircraftState", leading "::" optional); nullptr if none.
  const Type* find(const std::string& qualified) const;
  // The structs and enums in the order the text defines them.
  const std::vector<const Type*>& defined() const { return defined_; }

 private:
  std::map<std::string, std::unique_ptr<Type>> types_;
  std::vector<const Type*> defined_;
  friend class Parser;
};

// The path of entry k (row-major) of a member: "x[2]", "m[1][0]"; the member's path for a scalar.
std::string element_path(const std::string& member_path, const std::vector<std::uint32_t>& dims, std::size_t k);

// The leaves of `root` in serialization order.
std::vector<Leaf> flatten(const Type& root);

// Decodes one serialized sample (encapsulation header included) into one Value per leaf of
// flatten(root). Returns false when the data is short or the encapsulation is not XCDR1 plain CDR.
bool decode(const Type& root, const std::uint8_t* data, std::size_t size, std::vector<Value>& out);

// The inverse: one Value per leaf of flatten(root) (the kind of each leaf's type; enums by
// enumerator name in s) serialized as Fast DDS 2.x does, little endian, encapsulation included.
// Throws IdlError naming the leaf whose value is missing, of another kind or not an enumerator.
std::vector<std::uint8_t> encode(const Type& root, const std::vector<Value>& values);

}  // namespace fcs::idl
