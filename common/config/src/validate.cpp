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

std::string bound_text(const Key& k) {
  const char* op = k.op == Op::kGreater ? "> " : k.op == Op::kGreaterEqual ? ">= " : "< ";
  return op + shortest(k.limit);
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

// One pass over a document: each mapping checked against the keys the schema declares under it.
class Validator {
 public:
  Validator(const YamlDoc& doc, const schema::FileSchema& schema, Values& out) : d_(doc), s_(schema), out_(out) {}

  // The mapping at `concrete` ("faults[1]"), declared under `spath` ("faults[]"). The keys that
  // decide which others belong (a `type`) are checked first, then unknown keys, then the rest in order.
  void mapping(const YAML::Node& map, const std::string& concrete, const std::string& spath) {
    const std::vector<const Key*> kids = children(spath);
    std::vector<bool> done(kids.size(), false);
    for (std::size_t i = 0; i < kids.size(); ++i) {
      if (decides(*kids[i], kids)) {
        one(*kids[i], map, concrete);
        done[i] = true;
      }
    }
    std::vector<std::string> known;
    for (const Key* k : kids) {
      if (active(*k, concrete)) known.push_back(schema::leaf_name(k->path));
    }
    d_.only_keys(map, concrete, known);
    for (std::size_t i = 0; i < kids.size(); ++i) {
      if (!done[i] && active(*kids[i], concrete)) one(*kids[i], map, concrete);
    }
  }

 private:
  std::vector<const Key*> children(const std::string& spath) const {
    std::vector<const Key*> out;
    for (const Key& k : s_.keys) {
      if (schema::parent_path(k.path) == spath) out.push_back(&k);
    }
    return out;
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

  void one(const Key& k, const YAML::Node& map, const std::string& concrete) {
    const std::string leaf = schema::leaf_name(k.path);
    const std::string full = YamlDoc::join(concrete, leaf);
    const YAML::Node n = map[leaf];
    if (!n.IsDefined()) {
      if (k.required) d_.child(map, concrete, leaf);  // throws "is missing"
      defaults(k, concrete);
      return;
    }
    Value v;
    v.key = &k;
    v.node = n;
    read(k, map, concrete, v);
    out_.set(full, std::move(v));
  }

  void read(const Key& k, const YAML::Node& map, const std::string& concrete, Value& v) {
    const std::string leaf = schema::leaf_name(k.path);
    const std::string full = YamlDoc::join(concrete, leaf);
    switch (k.type) {
      case Type::kNumber:
        v.number = number(k, map, concrete);
        break;
      case Type::kInteger:
        v.integer = d_.integer(map, concrete, leaf, static_cast<int>(k.min_integer), static_cast<int>(k.max_integer));
        v.number = static_cast<double>(v.integer);
        break;
      case Type::kBool:
        v.flag = d_.boolean(map, concrete, leaf);
        break;
      case Type::kString:
      case Type::kPreset:
        v.text = d_.string(map, concrete, leaf);
        break;
      case Type::kEnum:
        v.text = d_.one_of(map, concrete, leaf, k.values);
        break;
      case Type::kVector:
        v.numbers = vector(k, map, concrete);
        break;
      case Type::kMatrix:
        v.numbers = d_.matrix_entries(map, concrete, leaf, k.rows, k.cols);
        break;
      case Type::kSection:
        mapping(d_.mapping(map, concrete, leaf), full, k.path);
        break;
      case Type::kNamedSections:
        named(k, d_.mapping(map, concrete, leaf), full);
        break;
      case Type::kList:
        v.count = list(k, v.node, full);
        break;
    }
  }

  // A bound without a note is part of what a number must be; one with a note is its own check.
  double number(const Key& k, const YAML::Node& map, const std::string& concrete) const {
    const std::string leaf = schema::leaf_name(k.path);
    const std::string full = YamlDoc::join(concrete, leaf);
    if (k.op == Op::kNone) return d_.to_number(map[leaf], full);
    if (k.bound_note.empty()) {
      const std::string expected = "a finite number " + bound_text(k);
      return d_.bounded(map, concrete, leaf, expected.c_str(), [&k](double x) { return within(k, x); });
    }
    const double v = d_.to_number(map[leaf], full);
    if (!within(k, v)) d_.fail(full, "a number " + bound_text(k) + " (" + k.bound_note + ")", map[leaf]);
    return v;
  }

  std::vector<double> vector(const Key& k, const YAML::Node& map, const std::string& concrete) const {
    const std::string leaf = schema::leaf_name(k.path);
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
  void named(const Key& k, const YAML::Node& map, const std::string& full) {
    for (const auto& kv : map) {
      const std::string name = d_.key_name(kv.first, full);
      if (std::find(k.values.begin(), k.values.end(), name) == k.values.end()) {
        d_.fail_msg(YamlDoc::join(full, name), "unknown " + k.noun + " (known: " + YamlDoc::comma_list(k.values) + ")");
      }
    }
    for (const std::string& name : k.values) {
      mapping(d_.mapping(map, full, name), YamlDoc::join(full, name), k.path + ".<" + k.noun + ">");
    }
  }

  std::size_t list(const Key& k, const YAML::Node& n, const std::string& full) {
    if (!n.IsSequence()) d_.fail(full, k.list_expected, n);
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string entry = full + "[" + std::to_string(i) + "]";
      if (!n[i].IsMap()) d_.fail(entry, k.entry_expected, n[i]);
      mapping(n[i], entry, k.path + "[]");
    }
    return n.size();
  }

  // An absent optional key takes its default, read as if written; an absent section, its keys'.
  void defaults(const Key& k, const std::string& concrete) {
    const std::string leaf = schema::leaf_name(k.path);
    if (k.type == Type::kSection) {
      for (const Key* c : children(k.path)) defaults(*c, YamlDoc::join(concrete, leaf));
      return;
    }
    if (k.default_value.empty()) return;
    YAML::Node holder(YAML::NodeType::Map);
    holder[leaf] = YAML::Load(k.default_value);
    Value v;
    v.key = &k;
    v.node = holder[leaf];
    read(k, holder, concrete, v);
    out_.set(YamlDoc::join(concrete, leaf), std::move(v));
  }

  const YamlDoc& d_;
  const schema::FileSchema& s_;
  Values& out_;
};

}  // namespace

const Value& Values::at(const std::string& path) const {
  const auto it = values_.find(path);
  if (it == values_.end()) throw std::logic_error(doc_->path() + ": '" + path + "' was not validated");
  return it->second;
}

const std::vector<double>& Values::entries(const std::string& path, std::size_t n) const {
  const Value& v = at(path);
  if (v.numbers.size() != n) throw std::logic_error(doc_->path() + ": '" + path + "' has another shape");
  return v.numbers;
}

Values validate(const YamlDoc& doc, const schema::FileSchema& schema) {
  Values out(doc);
  Validator(doc, schema, out).mapping(doc.root(), "", "");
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
