#include "fcs/config/idl_fields.hpp"

#include "fcs/idl_cdr.hpp"
#include "fcs/idl_facts.hpp"
#include "fcs/idl_text.hpp"

#include <map>
#include <stdexcept>

namespace fcs::config {
namespace {

const char* kind_name(idl::Kind k) {
  using idl::Kind;
  static const std::map<Kind, const char*> names = {
      {Kind::Bool, "boolean"},  {Kind::Octet, "octet"},     {Kind::Char, "char"},       {Kind::Int16, "int16"},
      {Kind::UInt16, "uint16"}, {Kind::Int32, "int32"},     {Kind::UInt32, "uint32"},   {Kind::Int64, "int64"},
      {Kind::UInt64, "uint64"}, {Kind::Float32, "float32"}, {Kind::Float64, "float64"}, {Kind::String, "string"},
      {Kind::Enum, "enum"},     {Kind::Struct, "struct"}};
  return names.at(k);
}

}  // namespace

std::vector<IdlField> idl_fields(const std::string& type_name) {
  static const std::string text(idl::fcs_idl_text());
  static const idl::Schema schema(text);
  const idl::Type* type = schema.find(type_name);
  if (type == nullptr) throw std::invalid_argument("the IDL has no type " + type_name);
  std::vector<IdlField> out;
  for (const idl::LeafFacts& leaf : idl::leaf_facts(schema, *type)) {
    IdlField f;
    f.path = leaf.path;
    f.type = kind_name(leaf.kind);
    if (leaf.enum_type != nullptr) f.values = leaf.enum_type->enumerators;
    f.unit = leaf.unit;
    f.meaning = leaf.meaning;
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace fcs::config
