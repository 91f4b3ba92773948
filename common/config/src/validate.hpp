// Validation driven by the schema tables: a YamlDoc checked key by key against its FileSchema
// (type, range, unknown keys, required keys, defaults) into Values, which the loaders read into
// their structs. Rules across keys stay in the loaders. Internal to fcs_config.
#pragma once

#include "fcs/config/schema.hpp"
#include "yaml_doc.hpp"

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace fcs::config::detail {

// One validated key, in the form its type reads.
struct Value {
  const schema::Key* key = nullptr;
  YAML::Node node;  // as written (a default: the default's YAML)
  double number = 0.0;
  long long integer = 0;
  bool flag = false;
  std::string text;
  std::vector<double> numbers;  // kVector; kMatrix row by row
  std::size_t count = 0;        // kList: entries
};

// The validated keys of one document by concrete path ("faults[0].at_s"). Reading a path that was
// not validated is a loader bug: std::logic_error.
class Values {
 public:
  explicit Values(const YamlDoc& doc) : doc_(&doc) {}

  bool has(const std::string& path) const { return values_.count(path) != 0; }
  const Value& at(const std::string& path) const;
  double number(const std::string& path) const { return at(path).number; }
  int integer(const std::string& path) const { return static_cast<int>(at(path).integer); }
  bool flag(const std::string& path) const { return at(path).flag; }
  const std::string& text(const std::string& path) const { return at(path).text; }
  std::size_t count(const std::string& path) const { return at(path).count; }
  const YAML::Node& node(const std::string& path) const { return at(path).node; }
  template <int N>
  Eigen::Matrix<double, N, 1> vector(const std::string& path) const {
    return Eigen::Map<const Eigen::Matrix<double, N, 1>>(entries(path, N).data());
  }
  template <int R, int C>
  Eigen::Matrix<double, R, C> matrix(const std::string& path) const {
    constexpr std::size_t kEntries = static_cast<std::size_t>(R) * static_cast<std::size_t>(C);
    return Eigen::Map<const Eigen::Matrix<double, R, C, Eigen::RowMajor>>(entries(path, kEntries).data());
  }

  // "FILE: key 'PATH': expected EXPECTED, got <what PATH holds>" (rules across keys).
  [[noreturn]] void fail(const std::string& path, const std::string& expected) const {
    doc_->fail(path, expected, node(path));
  }
  const YamlDoc& doc() const { return *doc_; }
  const std::map<std::string, Value>& all() const { return values_; }
  // Each path once. Inserted, not assigned: YAML::Node's assignment can throw, and it writes
  // through to the node the entry held.
  void set(const std::string& path, Value v) {
    if (!values_.emplace(path, std::move(v)).second) {
      throw std::logic_error(doc_->path() + ": '" + path + "' validated twice");
    }
  }

 private:
  const std::vector<double>& entries(const std::string& path, std::size_t n) const;

  const YamlDoc* doc_;
  std::map<std::string, Value> values_;
};

// Checks the whole document against the schema; throws ConfigError naming file, key and expectation.
Values validate(const YamlDoc& doc, const schema::FileSchema& schema);

// A number in its shortest form that reads back exactly ("0.001", "1e-09"); whole numbers in full ("1000000").
std::string shortest(double v);

}  // namespace fcs::config::detail
