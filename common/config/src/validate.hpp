// Validation driven by the schema tables: a YamlDoc checked key by key against its FileSchema
// (type, range, unknown keys, required keys, defaults) into Values, which the loaders read into
// their structs through the keys' bindings (binding.hpp). Rules across keys stay in the loaders.
// Internal to fcs_config (and fcs_campaign).
#pragma once

#include "fcs/config/schema.hpp"
#include "yaml_doc.hpp"

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace fcs::config::detail {

// The index of each list entry and named section on a key's way, outermost first:
// faults[2].at_s -> {2}; surfaces.left_amt.rate_limit_deg_s -> {3}.
using Indices = std::vector<std::size_t>;

// One validated key, in the form its type reads.
struct Value {
  const schema::Key* key = nullptr;
  std::string path;        // concrete: "faults[0].at_s"
  Indices at;              // of the mapping the key is in
  YAML::Node node;         // as written (a default: the default's YAML)
  bool defaulted = false;  // absent: the schema's default
  double number = 0.0;
  long long integer = 0;
  bool flag = false;
  std::string text;
  std::vector<double> numbers;     // kVector; kMatrix row by row; kDistribution: the choice's numbers
  std::vector<std::string> names;  // kNames; kDistribution of names: the fixed name or the choice's names
  std::size_t count = 0;           // kList, kMapOf: entries
  // kDistribution: "fixed" (`number` or names[0]), "uniform", "normal" or "choice"; where each
  // number of its support was written, for the range checks of the campaign loader.
  std::string distribution;
  double min = 0.0, max = 0.0, mean = 0.0, sigma = 0.0;
  std::vector<double> weights;
  struct Point {
    double value;
    std::string key;
    YAML::Node node;
  };
  std::vector<Point> support;
};

// The validated keys of one document by concrete path ("faults[0].at_s"), in the order they were
// validated (a list before its entries). Reading a path that was not validated is a loader bug:
// std::logic_error.
class Values {
 public:
  explicit Values(const YamlDoc& doc) : doc_(&doc) {}

  bool has(const std::string& path) const { return values_.count(path) != 0; }
  // Written in the file (not a default).
  bool given(const std::string& path) const { return has(path) && !at(path).defaulted; }
  const Value& at(const std::string& path) const;
  double number(const std::string& path) const { return at(path).number; }
  int integer(const std::string& path) const { return static_cast<int>(at(path).integer); }
  bool flag(const std::string& path) const { return at(path).flag; }
  const std::string& text(const std::string& path) const { return at(path).text; }
  std::size_t count(const std::string& path) const { return at(path).count; }
  const YAML::Node& node(const std::string& path) const { return at(path).node; }

  // "FILE: key 'PATH': expected EXPECTED, got <what PATH holds>" (rules across keys).
  [[noreturn]] void fail(const std::string& path, const std::string& expected) const {
    doc_->fail(path, expected, node(path));
  }
  const YamlDoc& doc() const { return *doc_; }
  const std::vector<std::string>& order() const { return order_; }
  // Each path once. Inserted, not assigned: YAML::Node's assignment can throw, and it writes
  // through to the node the entry held.
  void set(const std::string& path, Value v) {
    if (!values_.emplace(path, std::move(v)).second) {
      throw std::logic_error(doc_->path() + ": '" + path + "' validated twice");
    }
    order_.push_back(path);
  }

 private:
  const YamlDoc* doc_;
  std::map<std::string, Value> values_;
  std::vector<std::string> order_;
};

// Checks the whole document against the schema; throws ConfigError naming file, key and expectation.
Values validate(const YamlDoc& doc, const schema::FileSchema& schema);
// Checks one mapping of the document as the entry `concrete` ("faults[3]") of the schema's list
// or section `spath` ("faults[]"), whose indices are `at`.
Values validate_entry(const YamlDoc& doc, const schema::FileSchema& schema, const YAML::Node& map,
                      const std::string& spath, const std::string& concrete, const Indices& at);

// Whether v keeps the key's bound (a key without one: always), and the bound as messages state it ("> 0").
bool within(const schema::Key& k, double v);
std::string bound_text(const schema::Key& k);
// The values a key takes, as docs/CONFIG.md's Range column states them ("> 0", "[1, 100]", "each > 0"; "" any).
std::string range_text(const schema::Key& k);

// A number in its shortest form that reads back exactly ("0.001", "1e-09"); whole numbers in full ("1000000").
std::string shortest(double v);

}  // namespace fcs::config::detail
