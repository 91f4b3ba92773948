// The builders the schema tables are written with (tables.cpp; fcs_campaign's campaign table), and
// the resolution of a concrete key path to its declaration. Internal to fcs_config (and fcs_campaign).
#pragma once

#include "binding.hpp"
#include "fcs/config/schema.hpp"

#include <initializer_list>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace fcs::config::schema::table {

inline Key key(const std::string& path, Type type, const std::string& unit = "") {
  Key k;
  k.path = path;
  k.type = type;
  k.unit = unit;
  return k;
}
inline Key number(const std::string& path, const std::string& unit = "") { return key(path, Type::kNumber, unit); }
inline Key whole(const std::string& path, long long min_value, long long max_value = kMaxInteger,
                 const std::string& unit = "") {
  Key k = key(path, Type::kInteger, unit);
  k.min_integer = min_value;
  k.max_integer = max_value;
  return k;
}
inline Key flag(const std::string& path) { return key(path, Type::kBool); }
inline Key text(const std::string& path) { return key(path, Type::kString); }

// The names of an enum key and the value each stands for.
using Choices = std::vector<std::pair<std::string, int>>;
// Names standing for their positions (a surface's index, a reference channel's axis).
inline Choices indexed(const std::vector<std::string>& names) {
  Choices c;
  for (std::size_t i = 0; i < names.size(); ++i) c.emplace_back(names[i], static_cast<int>(i));
  return c;
}
// The core's names of an enum's values, so that a table restates none of them.
template <class E, class NameOf>
Choices named_by(NameOf name_of, std::initializer_list<E> values) {
  Choices c;
  for (E e : values) c.emplace_back(name_of(e), static_cast<int>(e));
  return c;
}
// Every value of an enum numbered 0 to count - 1.
template <class E, class NameOf>
Choices named_by(NameOf name_of, int count) {
  Choices c;
  for (int i = 0; i < count; ++i) c.emplace_back(name_of(static_cast<E>(i)), i);
  return c;
}
// Names the core has no function for: declared here, with their values.
template <class E>
Choices named(std::initializer_list<std::pair<const char*, E>> names) {
  Choices c;
  for (const auto& [n, e] : names) c.emplace_back(n, static_cast<int>(e));
  return c;
}
inline std::vector<std::string> names_of(const Choices& c) {
  std::vector<std::string> out;
  out.reserve(c.size());
  for (const auto& [n, v] : c) out.push_back(n);
  return out;
}

inline Key choice(const std::string& path, const Choices& choices) {
  Key k = key(path, Type::kEnum);
  for (const auto& [n, v] : choices) {
    k.values.push_back(n);
    k.enum_values.push_back(v);
  }
  return k;
}
inline Key preset(const std::string& path, const std::string& dir) {
  Key k = key(path, Type::kPreset);
  k.noun = dir;
  return k;
}
inline Key file(const std::string& path, const std::string& what) {
  Key k = key(path, Type::kFile);
  k.noun = what;
  return k;
}
inline Key numbers(const std::string& path, std::size_t n, const std::string& unit = "") {
  Key k = key(path, Type::kVector, unit);
  k.cols = n;
  return k;
}
inline Key matrix(const std::string& path, std::size_t rows, std::size_t cols, const std::string& unit = "") {
  Key k = key(path, Type::kMatrix, unit);
  k.rows = rows;
  k.cols = cols;
  return k;
}
// A list key (kList, kNames): what it must be, as messages say it, and how many entries at least.
inline Key listed(const std::string& path, Type type, const std::string& list_expected, std::size_t min_entries) {
  Key k = key(path, type);
  k.list_expected = list_expected;
  k.min_entries = min_entries;
  return k;
}
inline Key names(const std::string& path, const std::vector<std::string>& choices, const std::string& list_expected,
                 std::size_t min_entries = 0) {
  Key k = listed(path, Type::kNames, list_expected, min_entries);
  k.values = choices;
  return k;
}
inline Key section(const std::string& path) { return key(path, Type::kSection); }
inline Key named_sections(const std::string& path, const std::string& noun, const std::vector<std::string>& names) {
  Key k = key(path, Type::kNamedSections);
  k.noun = noun;
  k.values = names;
  return k;
}
inline Key map_of(const std::string& path, const std::string& noun, const std::string& expected) {
  Key k = key(path, Type::kMapOf);
  k.noun = noun;
  k.list_expected = expected;
  return k;
}
inline Key list(const std::string& path, const std::string& list_expected, const std::string& entry_expected,
                std::size_t min_entries = 0) {
  Key k = listed(path, Type::kList, list_expected, min_entries);
  k.entry_expected = entry_expected;
  return k;
}
// names: a distribution of names (each one of them); empty: of numbers.
inline Key distribution(const std::string& path, const std::vector<std::string>& names = {},
                        const std::string& unit = "") {
  Key k = key(path, Type::kDistribution, unit);
  k.values = names;
  return k;
}

inline std::vector<std::string> surface_names() { return {kSurfaceNames.begin(), kSurfaceNames.end()}; }

}  // namespace fcs::config::schema::table

namespace fcs::config::detail {

// A concrete path's declaration and the indices of its list entries and named sections.
struct Resolved {
  const schema::Key* key = nullptr;
  Indices at;
};
std::optional<Resolved> resolve(const schema::FileSchema& schema, const std::string& concrete_path);

// The keys declared directly under `spath` ("" for the top level, "faults[]", "surfaces.<surface>").
std::vector<const schema::Key*> children(const schema::FileSchema& schema, const std::string& spath);

}  // namespace fcs::config::detail
