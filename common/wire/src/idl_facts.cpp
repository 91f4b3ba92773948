#include "fcs/idl_facts.hpp"

#include "fcs/units.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <regex>

namespace fcs::idl {

namespace {

bool integer(Kind k) {
  return k == Kind::Int16 || k == Kind::UInt16 || k == Kind::Int32 || k == Kind::UInt32 || k == Kind::Int64 ||
         k == Kind::UInt64 || k == Kind::Octet;
}

// The unit of entry `index`: "[alpha rad, beta rad, ...]" at the start of the comment for an array,
// else the last "(...)" of the comment when it is one word ("(-)": none).
std::string unit_in_comment(const std::string& comment, std::size_t index, bool array, bool* found) {
  static const std::regex paren(R"(\(([^()\s]{1,12})\)\s*$)");
  static const std::regex list(R"(^\[([^\]]*)\])");
  std::smatch m;
  *found = false;
  if (array && std::regex_search(comment, m, list)) {
    std::vector<std::string> entries;
    std::string rest = m[1].str();
    for (std::size_t b = 0;;) {
      const std::size_t e = rest.find(',', b);
      entries.push_back(rest.substr(b, e == std::string::npos ? std::string::npos : e - b));
      if (e == std::string::npos) break;
      b = e + 1;
    }
    if (index < entries.size()) {
      const std::string& e = entries[index];
      const auto last = e.find_last_of(' ');
      if (last != std::string::npos) {
        *found = true;
        return e.substr(last + 1);
      }
    }
  }
  if (std::regex_search(comment, m, paren)) {
    *found = true;
    return m[1] == "-" ? "" : m[1].str();
  }
  return "";
}

double bound_value(const std::string& text, const std::string& comment) {
  if (text == "inf") return HUGE_VAL;
  if (text == "-inf") return -HUGE_VAL;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0') throw IdlError("range bound '" + text + "' is not a number in: " + comment);
  return v;
}

std::optional<Range> range_in_comment(const std::string& comment) {
  static const std::regex range(R"((^|\s)in ([\[(])\s*([^,\s]+)\s*,\s*([^\])\s]+)\s*([\])]))");
  std::smatch m;
  if (!std::regex_search(comment, m, range)) return std::nullopt;
  Range r;
  r.min_open = m[2] == "(";
  r.max_open = m[5] == ")";
  r.min = bound_value(m[3], comment);
  r.max = bound_value(m[4], comment);
  if (!(r.min <= r.max)) throw IdlError("range [" + m[3].str() + ", " + m[4].str() + "] is empty in: " + comment);
  return r;
}

void collect(const Schema& schema, const Type& t, const std::string& prefix, std::vector<LeafFacts>& out) {
  for (const Member& m : t.members) {
    std::size_t count = 1;
    for (std::uint32_t d : m.dims) count *= d;
    const std::string member_path = prefix + m.name;
    for (std::size_t k = 0; k < count; ++k) {
      const std::string path = element_path(member_path, m.dims, k);
      if (m.type->kind == Kind::Struct) {
        collect(schema, *m.type, path + ".", out);
        continue;
      }
      LeafFacts f;
      f.path = path;
      f.member_path = member_path;
      f.index = k;
      f.array = !m.dims.empty();
      f.kind = m.type->kind;
      f.string_bound = m.string_bound;
      f.key = m.key;
      f.meaning = m.comment;
      if (m.type->kind == Kind::Enum) f.enum_type = m.type;
      if (integer(m.type->kind)) f.enum_type = enum_named_in(schema, m.comment);
      bool found = false;
      f.unit = unit_in_comment(m.comment, k, f.array, &found);
      if (!found) f.unit = units::unit_of_name(m.name);
      f.range = range_in_comment(m.comment);
      out.push_back(std::move(f));
    }
  }
}

}  // namespace

const Type* enum_named_in(const Schema& schema, const std::string& comment) {
  for (const Type* t : schema.defined()) {
    if (t->kind != Kind::Enum) continue;
    const std::string name = t->name.substr(t->name.rfind(':') + 1);
    for (std::size_t at = comment.find(name); at != std::string::npos; at = comment.find(name, at + 1)) {
      const auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
      const bool starts = at == 0 || !word(comment[at - 1]);
      const bool ends = at + name.size() == comment.size() || !word(comment[at + name.size()]);
      if (starts && ends) return t;
    }
  }
  return nullptr;
}

std::vector<LeafFacts> leaf_facts(const Schema& schema, const Type& root) {
  std::vector<LeafFacts> out;
  collect(schema, root, "", out);
  return out;
}

}  // namespace fcs::idl
