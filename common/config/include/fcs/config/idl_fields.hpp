// The fields of the topic types of the built-in idl/fcs.idl as the dictionary lists them: each leaf's
// path, type, unit (from the member's IDL comment, else the unit its name announces) and meaning.
// fcs-dictionary writes them to fcs_dictionary.json; the fdir watch tables are checked against them.
#pragma once

#include <string>
#include <vector>

namespace fcs::config {

struct IdlField {
  std::string path;  // "x[2]", "loop.steps_processed"
  std::string type;  // "float64", "int64", "boolean", "enum", ...
  std::string unit;  // "rad", "rad/s", "" for none
  std::string meaning;
  std::vector<std::string> values;  // enum: the enumerators
};

// The leaves of `type_name` ("fcs::msg::AircraftState"); throws std::invalid_argument when the IDL
// has no such type.
std::vector<IdlField> idl_fields(const std::string& type_name);

}  // namespace fcs::config
