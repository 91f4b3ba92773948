// The list of file kinds (fcs_config's tables, then those added) and the resolution of concrete
// key paths against a table.
#include "fcs/config/schema.hpp"

#include "table.hpp"

#include <algorithm>
#include <stdexcept>

namespace fcs::config::schema {

namespace table {
std::vector<FileSchema> builtin_schemas();  // tables.cpp
}  // namespace table

namespace {

std::deque<FileSchema>& registry() {
  static std::deque<FileSchema> all = [] {
    std::deque<FileSchema> d;
    for (FileSchema& s : table::builtin_schemas()) d.push_back(std::move(s));
    return d;
  }();
  return all;
}

}  // namespace

const std::deque<FileSchema>& file_schemas() { return registry(); }

void add_file_schema(const FileSchema& schema) {
  for (const FileSchema& s : registry()) {
    if (s.kind == schema.kind) return;
  }
  registry().push_back(schema);
}

const FileSchema& file_schema(FileKind kind) {
  for (const FileSchema& s : file_schemas()) {
    if (s.kind == kind) return s;
  }
  throw std::logic_error("no schema for this file kind (a kind declared outside fcs_config must be added first)");
}

const FileSchema* file_schema(const std::string& name) {
  for (const FileSchema& s : file_schemas()) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::string parent_path(const std::string& schema_path) {
  const auto dot = schema_path.rfind('.');
  return dot == std::string::npos ? "" : schema_path.substr(0, dot);
}

std::string leaf_name(const std::string& schema_path) {
  const auto dot = schema_path.rfind('.');
  return dot == std::string::npos ? schema_path : schema_path.substr(dot + 1);
}

const Key* find_key(const FileSchema& schema, const std::string& concrete_path) {
  const auto r = detail::resolve(schema, concrete_path);
  return r ? r->key : nullptr;
}

}  // namespace fcs::config::schema

namespace fcs::config::detail {

namespace {

using schema::Key;
using schema::Type;

const Key* declared(const schema::FileSchema& schema, const std::string& schema_path) {
  for (const Key& k : schema.keys) {
    if (k.path == schema_path) return &k;
  }
  return nullptr;
}

// "faults[12]" -> "faults" and 12; "faults" -> "faults" and none; "faults[x]" -> "" (not a path).
std::string strip_index(const std::string& segment, bool& indexed, std::size_t& index) {
  const auto open = segment.find('[');
  indexed = open != std::string::npos;
  if (!indexed) return segment;
  const std::string digits = segment.substr(open + 1, segment.size() - open - 2);
  const bool ok = segment.back() == ']' && !digits.empty() && digits.size() < 10 &&
                  digits.find_first_not_of("0123456789") == std::string::npos;
  if (!ok) return "";
  index = std::stoul(digits);
  return segment.substr(0, open);
}

}  // namespace

std::optional<Resolved> resolve(const schema::FileSchema& schema, const std::string& concrete_path) {
  Resolved out;
  std::string spath;
  const Key* k = nullptr;
  std::size_t from = 0;
  while (from <= concrete_path.size()) {
    // The name of a kMapOf entry is the rest of the path (campaign dispersions: "actuator.slope").
    if (k != nullptr && k->type == Type::kMapOf) {
      const std::vector<const Key*> each = children(schema, k->path);
      if (each.size() != 1 || from == concrete_path.size()) return std::nullopt;
      out.key = each[0];
      return out;
    }
    const auto dot = concrete_path.find('.', from);
    const std::string segment = concrete_path.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
    from = dot == std::string::npos ? concrete_path.size() + 1 : dot + 1;
    bool indexed = false;
    std::size_t index = 0;
    const std::string name = strip_index(segment, indexed, index);
    if (name.empty()) return std::nullopt;
    const bool by_name = k != nullptr && k->type == Type::kNamedSections;
    if (by_name) {
      const auto at = std::find(k->values.begin(), k->values.end(), name);
      if (at == k->values.end()) return std::nullopt;
      out.at.push_back(static_cast<std::size_t>(at - k->values.begin()));
      spath.append(".<").append(k->noun).append(">");
    } else if (spath.empty()) {
      spath = name;
    } else {
      spath.append(".").append(name);
    }
    k = by_name ? nullptr : declared(schema, spath);
    if (!by_name && k == nullptr) return std::nullopt;
    if (indexed) {
      if (k == nullptr || k->type != Type::kList) return std::nullopt;
      out.at.push_back(index);
      spath += "[]";
      k = nullptr;
    }
  }
  if (k == nullptr) return std::nullopt;
  out.key = k;
  return out;
}

std::vector<const Key*> children(const schema::FileSchema& schema, const std::string& spath) {
  std::vector<const Key*> out;
  for (const Key& k : schema.keys) {
    if (schema::parent_path(k.path) == spath) out.push_back(&k);
  }
  return out;
}

}  // namespace fcs::config::detail
