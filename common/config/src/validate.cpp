#include "validate.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace fcs::config::detail {

namespace {

using schema::Key;
using schema::Op;
using schema::Type;

const char* const kDistributionExpected = "a number or a mapping {distribution: uniform | normal | choice, ...}";

// A default as the file would have written it: a plain scalar as such, anything else parsed.
YAML::Node default_node(const std::string& yaml) {
  const bool plain = yaml.find_first_of("[]{}:,#'\"&*!|>%@`\n") == std::string::npos;
  return plain ? YAML::Node(yaml) : YAML::Load(yaml);
}

// One pass over a document: each mapping checked against the keys the schema declares under it.
class Validator {
 public:
  Validator(const YamlDoc& doc, const schema::FileSchema& schema, Values& out) : d_(doc), out_(out) {
    for (const Key& k : schema.keys) children_[schema::parent_path(k.path)].push_back(&k);
  }

  // The mapping at `concrete` ("faults[1]"), declared under `spath` ("faults[]"). The keys that
  // decide which others belong (a `type`) are checked first, then unknown keys, then the rest in order.
  void mapping(const YAML::Node& map, const std::string& concrete, const std::string& spath, const Indices& at) {
    const std::vector<const Key*>& kids = children(spath);
    std::vector<bool> done(kids.size(), false);
    for (std::size_t i = 0; i < kids.size(); ++i) {
      if (decides(*kids[i], kids)) {
        one(*kids[i], map, concrete, at);
        done[i] = true;
      }
    }
    std::vector<std::string> known;
    for (const Key* k : kids) {
      if (active(*k, concrete)) known.push_back(schema::leaf_name(k->path));
    }
    d_.only_keys(map, concrete, known);
    for (std::size_t i = 0; i < kids.size(); ++i) {
      if (!done[i] && active(*kids[i], concrete)) one(*kids[i], map, concrete, at);
    }
  }

 private:
  const std::vector<const Key*>& children(const std::string& spath) const {
    static const std::vector<const Key*> none;
    const auto it = children_.find(spath);
    return it == children_.end() ? none : it->second;
  }
  static bool decides(const Key& k, const std::vector<const Key*>& siblings) {
    const std::string name = schema::leaf_name(k.path);
    for (const Key* s : siblings) {
      if (s->when_key == name) return true;
    }
    return false;
  }
  bool active(const Key& k, const std::string& concrete) const {
    if (k.when_key.empty()) return true;
    const std::string& v = out_.text(YamlDoc::join(concrete, k.when_key));
    for (const auto& w : k.when_values) {
      if (v == w) return true;
    }
    return false;
  }

  void one(const Key& k, const YAML::Node& map, const std::string& concrete, const Indices& at) {
    const std::string leaf = schema::leaf_name(k.path);
    const YAML::Node n = map[leaf];
    if (!n.IsDefined()) {
      if (k.required) d_.child(map, concrete, leaf);  // throws "is missing"
      defaults(k, concrete, at);
      return;
    }
    read(k, map, concrete, leaf, at, false);
  }

  // Key k, written as `leaf` of `map` (a kMapOf entry: its name), into out_. A list is stored
  // before its entries, so that the loaders size it before they fill it.
  void read(const Key& k, const YAML::Node& map, const std::string& concrete, const std::string& leaf,
            const Indices& at, bool defaulted) {
    const std::string full = YamlDoc::join(concrete, leaf);
    Value v;
    v.key = &k;
    v.path = full;
    v.at = at;
    v.node = map[leaf];
    v.defaulted = defaulted;
    switch (k.type) {
      case Type::kNumber:
        v.number = number(k, map, concrete, leaf);
        break;
      case Type::kInteger:
        v.integer = d_.integer(map, concrete, leaf, k.min_integer, k.max_integer);
        v.number = static_cast<double>(v.integer);
        break;
      case Type::kBool:
        v.flag = d_.boolean(map, concrete, leaf);
        break;
      case Type::kString:
      case Type::kPreset:
      case Type::kFile:
        v.text = d_.string(map, concrete, leaf);
        break;
      case Type::kEnum:
        v.text = d_.one_of(map, concrete, leaf, k.values);
        break;
      case Type::kVector:
        v.numbers = vector(k, map, concrete, leaf);
        break;
      case Type::kMatrix:
        v.numbers = d_.matrix_entries(map, concrete, leaf, k.rows, k.cols);
        break;
      case Type::kNames:
        if (!v.node.IsSequence() || v.node.size() < k.min_entries) d_.fail(full, k.list_expected, v.node);
        for (std::size_t i = 0; i < v.node.size(); ++i) {
          v.names.push_back(d_.name_of(v.node[i], full + "[" + std::to_string(i) + "]", k.values));
        }
        break;
      case Type::kSection: {
        const YAML::Node section = d_.mapping(map, concrete, leaf);
        out_.set(full, std::move(v));
        mapping(section, full, k.path, at);
        return;
      }
      case Type::kNamedSections: {
        const YAML::Node section = d_.mapping(map, concrete, leaf);
        out_.set(full, std::move(v));
        named(k, section, full, at);
        return;
      }
      case Type::kMapOf: {
        const YAML::Node entries = v.node;
        if (!entries.IsMap()) d_.fail(full, k.list_expected, entries);
        v.count = entries.size();
        out_.set(full, std::move(v));
        const std::vector<const Key*>& each = children(k.path);
        if (each.size() != 1) throw std::logic_error(k.path + ": a kMapOf key declares one key under it");
        for (const auto& kv : entries) read(*each[0], entries, full, d_.key_name(kv.first, full), at, false);
        return;
      }
      case Type::kList: {
        const YAML::Node list = v.node;
        if (!list.IsSequence() || list.size() < k.min_entries) d_.fail(full, k.list_expected, list);
        v.count = list.size();
        out_.set(full, std::move(v));
        for (std::size_t i = 0; i < list.size(); ++i) {
          const std::string entry = full + "[" + std::to_string(i) + "]";
          if (!list[i].IsMap()) d_.fail(entry, k.entry_expected, list[i]);
          Indices inner = at;
          inner.push_back(i);
          mapping(list[i], entry, k.path + "[]", inner);
        }
        return;
      }
      case Type::kDistribution:
        distribution(k, v.node, full, v);
        break;
      case Type::kValue: {
        // What it must be depends on the key it sets: the loader's rule reads it (fcs/config/parameters.hpp).
        bool scalars = v.node.IsScalar();
        if (v.node.IsSequence()) {
          scalars = true;
          for (std::size_t i = 0; i < v.node.size(); ++i) scalars = scalars && v.node[i].IsScalar();
        }
        if (!scalars) d_.fail(full, "a number, a list of numbers or a name", v.node);
        break;
      }
    }
    out_.set(full, std::move(v));
  }

  // A bound without a note is part of what a number must be; one with a note is its own check.
  double number(const Key& k, const YAML::Node& map, const std::string& concrete, const std::string& leaf) const {
    const std::string full = YamlDoc::join(concrete, leaf);
    if (k.op == Op::kNone) return d_.to_number(map[leaf], full);
    if (k.bound_note.empty()) {
      return d_.bounded(map, concrete, leaf, "a finite number " + bound_text(k),
                        [&k](double x) { return within(k, x); });
    }
    const double v = d_.to_number(map[leaf], full);
    if (!within(k, v)) d_.fail(full, "a number " + bound_text(k) + " (" + k.bound_note + ")", map[leaf]);
    return v;
  }

  std::vector<double> vector(const Key& k, const YAML::Node& map, const std::string& concrete,
                             const std::string& leaf) const {
    std::vector<double> v = d_.numbers(map, concrete, leaf, k.cols);
    const std::string note = k.bound_note.empty() ? "" : " (" + k.bound_note + ")";
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!within(k, v[i])) {
        d_.fail(YamlDoc::join(concrete, leaf) + "[" + std::to_string(i) + "]", "a number " + bound_text(k) + note,
                map[leaf][i]);
      }
    }
    return v;
  }

  // Every name of the key must be there, and nothing else.
  void named(const Key& k, const YAML::Node& map, const std::string& full, const Indices& at) {
    for (const auto& kv : map) {
      const std::string name = d_.key_name(kv.first, full);
      if (std::find(k.values.begin(), k.values.end(), name) == k.values.end()) {
        d_.fail_msg(YamlDoc::join(full, name), "unknown " + k.noun + " (known: " + YamlDoc::comma_list(k.values) + ")");
      }
    }
    for (std::size_t i = 0; i < k.values.size(); ++i) {
      Indices inner = at;
      inner.push_back(i);
      const std::string& name = k.values[i];
      mapping(d_.mapping(map, full, name), YamlDoc::join(full, name), k.path + ".<" + k.noun + ">", inner);
    }
  }

  // A number (fixed) or {distribution: uniform | normal | choice, ...}; of names when the key lists
  // them. Its support (each number it can draw from) is kept with where it was written.
  void distribution(const Key& k, const YAML::Node& n, const std::string& key, Value& v) const {
    const bool of_names = !k.values.empty();
    if (n.IsScalar()) {
      v.distribution = "fixed";
      if (of_names) {
        v.names.push_back(d_.name_of(n, key, k.values));
      } else {
        v.number = v.min = v.max = d_.to_number(n, key);
        v.support.push_back({v.number, key, n});
      }
      return;
    }
    if (!n.IsMap()) {
      d_.fail(key, of_names ? "a name or a mapping {distribution: choice, values: [...]}" : kDistributionExpected, n);
    }
    const std::vector<std::string> kinds =
        of_names ? std::vector<std::string>{"choice"} : std::vector<std::string>{"uniform", "normal", "choice"};
    v.distribution = d_.one_of(n, key, "distribution", kinds);
    if (v.distribution != "choice") {
      const bool normal = v.distribution == "normal";
      d_.only_keys(n, key,
                   normal ? std::vector<std::string>{"distribution", "mean", "sigma", "min", "max"}
                          : std::vector<std::string>{"distribution", "min", "max"});
      if (normal) {
        v.mean = d_.to_number(d_.child(n, key, "mean"), YamlDoc::join(key, "mean"));
        v.sigma = d_.bounded(n, key, "sigma", "a finite number > 0", [](double x) { return x > 0.0; });
      }
      v.min = d_.to_number(d_.child(n, key, "min"), YamlDoc::join(key, "min"));
      v.max = d_.to_number(d_.child(n, key, "max"), YamlDoc::join(key, "max"));
      if (!(v.max > v.min))
        d_.fail(YamlDoc::join(key, "max"), "a number greater than min (" + n["min"].Scalar() + ")", n["max"]);
      v.support.push_back({v.min, YamlDoc::join(key, "min"), n["min"]});
      v.support.push_back({v.max, YamlDoc::join(key, "max"), n["max"]});
      return;
    }
    d_.only_keys(n, key, {"distribution", "values", "weights"});
    const YAML::Node values = d_.child(n, key, "values");
    const std::string values_key = YamlDoc::join(key, "values");
    if (!values.IsSequence() || values.size() == 0)
      d_.fail(values_key, of_names ? "a non-empty list of names" : "a non-empty list of numbers", values);
    for (std::size_t i = 0; i < values.size(); ++i) {
      const std::string at = values_key + "[" + std::to_string(i) + "]";
      if (of_names) {
        v.names.push_back(d_.name_of(values[i], at, k.values));
      } else {
        v.numbers.push_back(d_.to_number(values[i], at));
        v.support.push_back({v.numbers.back(), at, values[i]});
      }
    }
    if (!n["weights"].IsDefined()) {
      v.weights.assign(values.size(), 1.0);
      return;
    }
    const YAML::Node w = n["weights"];
    const std::string wk = YamlDoc::join(key, "weights");
    if (!w.IsSequence() || w.size() != values.size())
      d_.fail(wk, "a list of " + std::to_string(values.size()) + " weights (one per value)", w);
    for (std::size_t i = 0; i < w.size(); ++i) {
      const std::string at = wk + "[" + std::to_string(i) + "]";
      const double x = d_.to_number(w[i], at);
      if (!(x > 0.0)) d_.fail(at, "a weight > 0", w[i]);
      v.weights.push_back(x);
    }
  }

  // An absent optional key takes its default, read as if written; an absent section, its keys'.
  void defaults(const Key& k, const std::string& concrete, const Indices& at) {
    const std::string leaf = schema::leaf_name(k.path);
    if (k.type == Type::kSection) {
      for (const Key* c : children(k.path)) defaults(*c, YamlDoc::join(concrete, leaf), at);
      return;
    }
    if (k.default_value.empty()) return;
    YAML::Node holder(YAML::NodeType::Map);
    holder[leaf] = default_node(k.default_value);
    read(k, holder, concrete, leaf, at, true);
  }

  const YamlDoc& d_;
  Values& out_;
  std::map<std::string, std::vector<const Key*>> children_;
};

}  // namespace

std::string bound_text(const Key& k) {
  const char* op = k.op == Op::kGreater ? "> " : k.op == Op::kGreaterEqual ? ">= " : "< ";
  return op + shortest(k.limit);
}

std::string range_text(const Key& k) {
  if (k.type == Type::kInteger) {
    const std::string lo = std::to_string(k.min_integer);
    return k.max_integer == schema::kMaxInteger ? ">= " + lo : "[" + lo + ", " + std::to_string(k.max_integer) + "]";
  }
  if (k.op == Op::kNone) return "";
  const char* op = k.op == Op::kGreater ? "> " : k.op == Op::kGreaterEqual ? ">= " : "< ";
  const std::string bound = (k.type == Type::kVector ? "each " : "") + std::string(op) + shortest(k.limit);
  return k.bound_note.empty() ? bound : bound + " (" + k.bound_note + ")";
}

bool within(const Key& k, double v) {
  switch (k.op) {
    case Op::kNone:
      return true;
    case Op::kGreater:
      return v > k.limit;
    case Op::kGreaterEqual:
      return v >= k.limit;
    case Op::kLess:
      return v < k.limit;
  }
  return false;
}

const Value& Values::at(const std::string& path) const {
  const auto it = values_.find(path);
  if (it == values_.end()) throw std::logic_error(doc_->path() + ": '" + path + "' was not validated");
  return it->second;
}

Values validate(const YamlDoc& doc, const schema::FileSchema& schema) {
  Values out(doc);
  Validator(doc, schema, out).mapping(doc.root(), "", "", {});
  return out;
}

Values validate_entry(const YamlDoc& doc, const schema::FileSchema& schema, const YAML::Node& map,
                      const std::string& spath, const std::string& concrete, const Indices& at) {
  Values out(doc);
  Validator(doc, schema, out).mapping(map, concrete, spath, at);
  return out;
}

std::string shortest(double v) {
  char buf[64];
  // Whole numbers without an exponent, so that a shell can do arithmetic with them.
  const bool whole = std::abs(v) < 1e15 && v == std::round(v);
  const auto r = whole ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed)
                       : std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace fcs::config::detail
