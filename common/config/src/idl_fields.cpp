#include "fcs/config/idl_fields.hpp"

#include "fcs/config/schema.hpp"
#include "fcs/idl_cdr.hpp"
#include "fcs/idl_text.hpp"

#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace fcs::config {
namespace {

// Each struct member's comment in the IDL text, by "Struct.member".
std::map<std::string, std::string> member_comments(const std::string& idl) {
  std::map<std::string, std::string> out;
  const std::regex open(R"(^\s*struct\s+(\w+)\s*\{)");
  const std::regex member(R"(^\s*[\w:<> ]+?\s+(\w+)(\[\d+\])*\s*;\s*//\s*(.*)$)");
  std::istringstream in(idl);
  std::string line, current;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, open)) {
      current = m[1];
    } else if (!current.empty() && line.find("};") != std::string::npos) {
      current.clear();
    } else if (!current.empty() && std::regex_search(line, m, member)) {
      out[current + "." + m[1].str()] = m[3];
    }
  }
  return out;
}

// The unit a member comment gives: its last "(...)" ("(rad)", "(-)", "(rad/s^2)"), or for an array
// commented "[alpha rad, beta rad, ...]" the last word of entry i.
std::string unit_of(const std::string& comment, std::size_t index, bool array) {
  static const std::regex paren(R"(\(([^()\s]{1,12})\)\s*$)");
  static const std::regex list(R"(^\[([^\]]*)\])");
  std::smatch m;
  if (array && std::regex_search(comment, m, list)) {
    std::vector<std::string> entries;
    std::stringstream ss(m[1].str());
    for (std::string e; std::getline(ss, e, ',');) entries.push_back(e);
    if (index < entries.size()) {
      const std::string e = entries[index];
      const auto last = e.find_last_of(' ');
      if (last != std::string::npos) return e.substr(last + 1);
    }
  }
  if (std::regex_search(comment, m, paren)) return m[1] == "-" ? "" : m[1].str();
  return "";
}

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
  static const std::map<std::string, std::string> comments = member_comments(text);
  const idl::Type* type = schema.find(type_name);
  if (type == nullptr) throw std::invalid_argument("the IDL has no type " + type_name);
  std::vector<IdlField> out;
  const std::string short_name = type->name.substr(type->name.rfind(':') + 1);
  for (const idl::Leaf& leaf : idl::flatten(*type)) {
    // "x[2]" -> member x, index 2; "loop.steps_processed" -> the nested struct's comment is not kept.
    const std::string top = leaf.path.substr(0, leaf.path.find_first_of("[."));
    const bool array = leaf.path.size() > top.size() && leaf.path[top.size()] == '[';
    const std::size_t index = array ? std::stoul(leaf.path.substr(top.size() + 1)) : 0;
    const auto c = comments.find(std::string(short_name).append(".").append(top));
    IdlField f;
    f.path = leaf.path;
    f.type = kind_name(leaf.kind);
    if (leaf.enum_type != nullptr) f.values = leaf.enum_type->enumerators;
    f.unit = c != comments.end() ? unit_of(c->second, index, array) : "";
    // Else the unit the name announces (`fixed_position_rad`, `processing_time_mean_us`), as config keys do.
    if (f.unit.empty()) {
      const std::string last = leaf.path.substr(leaf.path.find_last_of('.') + 1);
      f.unit = schema::unit_of_name(last.substr(0, last.find('[')));
    }
    if (c != comments.end()) f.meaning = c->second;
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace fcs::config
