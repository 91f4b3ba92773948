#include "tree.hpp"

#include <algorithm>
#include <charconv>
#include <map>
#include <stdexcept>

namespace fcs::config::tree {

namespace {

using detail::Bound;
using detail::PresetBound;
using schema::FileKind;
using schema::Type;

std::string joined(const std::vector<std::string>& parts, std::size_t n) {
  return tree::joined(std::vector<std::string>(parts.begin(), parts.begin() + static_cast<std::ptrdiff_t>(n)));
}

// `path` in one file's schema: a key, or a vector or matrix key followed by the names of an entry.
bool find_in(const schema::FileSchema& file, const std::string& path, TreeKey& out) {
  const std::vector<std::string> parts = segments(path);
  for (std::size_t n = parts.size(); n >= 1; --n) {
    const auto r = detail::resolve(file, joined(parts, n));
    if (!r) continue;
    const schema::Key& k = *r->key;
    const std::size_t rest = parts.size() - n;
    if (rest != 0 && ((k.type != Type::kVector && k.type != Type::kMatrix) || rest != k.entry_names.size())) {
      return false;
    }
    for (std::size_t d = 0; d < rest; ++d) {
      const auto& names = k.entry_names[d];
      const auto at = std::find(names.begin(), names.end(), parts[n + d]);
      if (at == names.end()) return false;
      out.entry.push_back(static_cast<std::size_t>(at - names.begin()));
    }
    out.file = &file;
    out.file_path = joined(parts, n);
    out.key = *r;
    return true;
  }
  return false;
}

const PresetBound<Scenario>& preset_of(const TreeKey& k) {
  return dynamic_cast<const PresetBound<Scenario>&>(detail::bound<Scenario>(*k.preset_key.key));
}

// Sets the scalar the path names, from segment i of it down (then the entry).
void write_at(YAML::Node node, const std::vector<std::string>& parts, std::size_t i, const TreeKey& k,
              const std::string& text) {
  if (i == parts.size()) {
    for (std::size_t d = 0; d + 1 < k.entry.size(); ++d) node.reset(node[k.entry[d]]);
    if (k.entry.empty()) {
      node = text;
    } else {
      node[k.entry.back()] = text;
    }
    return;
  }
  const std::string& part = parts[i];
  const auto open = part.find('[');
  if (open == std::string::npos) {
    write_at(node[part], parts, i + 1, k, text);
    return;
  }
  write_at(node[part.substr(0, open)][std::stoul(part.substr(open + 1))], parts, i + 1, k, text);
}

}  // namespace

std::vector<std::string> segments(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  while (true) {
    const std::size_t dot = path.find('.', from);
    parts.push_back(path.substr(from, dot == std::string::npos ? std::string::npos : dot - from));
    if (dot == std::string::npos) return parts;
    from = dot + 1;
  }
}

std::string joined(const std::vector<std::string>& parts) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? "." : "") + parts[i];
  return out;
}

std::optional<TreeKey> find(const std::string& path) {
  TreeKey out;
  out.path = path;
  const schema::FileSchema& scenario = schema::file_schema(FileKind::kScenario);
  const std::string first = path.substr(0, path.find_first_of(".["));
  const auto named = detail::resolve(scenario, first);
  if (named && named->key->type == Type::kPreset && first.size() < path.size() && path[first.size()] == '.') {
    const auto* preset = dynamic_cast<const PresetBound<Scenario>*>(named->key->binding.get());
    if (preset == nullptr) return std::nullopt;
    out.preset = first;
    out.preset_key = *named;
    if (!find_in(schema::file_schema(preset->kind()), path.substr(first.size() + 1), out)) return std::nullopt;
    return out;
  }
  if (!find_in(scenario, path, out)) return std::nullopt;
  return out;
}

void set_number(Scenario& s, const TreeKey& k, double x) {
  if (k.preset.empty()) {
    detail::bound<Scenario>(*k.key.key).set_number(s, k.key.at, k.entry, x);
  } else {
    preset_of(k).set_number_in(s, k.preset_key.at, *k.key.key, k.key.at, k.entry, x);
  }
}

double number(const Scenario& s, const TreeKey& k) {
  if (k.preset.empty()) return detail::bound<Scenario>(*k.key.key).number(s, k.key.at, k.entry);
  return preset_of(k).number_in(s, k.preset_key.at, *k.key.key, k.key.at, k.entry);
}

YAML::Node written(const Scenario& s, const TreeKey& k) {
  if (k.preset.empty()) return detail::bound<Scenario>(*k.key.key).write(s, k.key.at);
  return preset_of(k).write_in(s, k.preset_key.at, *k.key.key, k.key.at);
}

std::size_t entries(const Scenario& s, const TreeKey& k) {
  if (!k.preset.empty()) throw std::logic_error("config tree: lists of presets are not counted");
  return detail::bound<Scenario>(*k.key.key).size(s, k.key.at);
}

// NOLINTNEXTLINE(performance-unnecessary-value-param): a YAML::Node is a handle, written through
void write(YAML::Node doc, const TreeKey& k, const std::string& text) {
  write_at(doc, segments(k.file_path), 0, k, text);
}

void append_entry(Scenario& s, const std::string& list, const std::vector<std::pair<std::string, std::string>>& given) {
  const schema::FileSchema& scenario = schema::file_schema(FileKind::kScenario);
  const auto l = detail::resolve(scenario, list);
  if (!l || l->key->type != Type::kList) throw std::logic_error("config tree: " + list + " is not a list");
  const Bound<Scenario>& entries_of = detail::bound<Scenario>(*l->key);
  const std::size_t n = entries_of.size(s, l->at);
  const detail::YamlDoc doc("(" + list + ")", YAML::Node());
  const detail::Values none(doc);
  detail::Value count;
  count.key = l->key;
  count.at = l->at;
  count.count = n + 1;
  entries_of.read(s, count, none);
  const std::vector<const schema::Key*> keys = detail::children(scenario, l->key->path + "[]");
  std::map<std::string, std::string> text;  // each key's text, given or its default, as keys are read
  for (const auto& entry : given) {
    const std::string& leaf = entry.first;
    if (std::none_of(keys.begin(), keys.end(),
                     [&](const schema::Key* k) { return schema::leaf_name(k->path) == leaf; }))
      throw std::logic_error("config tree: " + list + " entries have no key " + leaf);
    text[leaf] = entry.second;
  }
  detail::Indices at = l->at;
  at.push_back(n);
  for (const schema::Key* k : keys) {
    const std::string leaf = schema::leaf_name(k->path);
    if (!k->when_key.empty()) {
      const auto decider = text.find(k->when_key);
      const bool active = decider != text.end() && std::find(k->when_values.begin(), k->when_values.end(),
                                                             decider->second) != k->when_values.end();
      if (!active) {
        if (text.count(leaf) != 0) throw std::logic_error("config tree: " + leaf + " given where its `when` fails");
        continue;
      }
    }
    if (text.count(leaf) == 0) {
      if (k->required) throw std::logic_error("config tree: " + list + " entry without its " + leaf);
      if (k->default_value.empty()) continue;
      text[leaf] = k->default_value;
    }
    detail::Value v;
    v.key = k;
    v.path = list + "[" + std::to_string(n) + "]." + leaf;
    v.at = at;
    v.text = text[leaf];
    if (k->type == Type::kNumber) {
      const char* end = v.text.data() + v.text.size();
      const auto r = std::from_chars(v.text.data(), end, v.number);
      if (r.ec != std::errc() || r.ptr != end) throw std::logic_error("config tree: " + v.path + " is not a number");
    } else if (k->type == Type::kEnum) {
      if (std::find(k->values.begin(), k->values.end(), v.text) == k->values.end())
        throw std::logic_error("config tree: " + v.path + " is not one of its names");
    } else if (k->type != Type::kString) {
      throw std::logic_error("config tree: " + v.path + " is not a number, a name or a string");
    }
    detail::bound<Scenario>(*k).read(s, v, none);
  }
}

}  // namespace fcs::config::tree
