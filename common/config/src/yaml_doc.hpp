// The YAML document wrapper under the schema validator (validate.cpp): every accessor throws
// ConfigError naming the file, the key and what was expected. Internal to fcs_config (and
// fcs_campaign).
#pragma once

#include "fcs/config/loader.hpp"
#include "fcs/config/schema.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fcs::config::detail {

inline std::string kind_of(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list of " + std::to_string(n.size());
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

// The files the loaders open on this thread while a FileLog lives (every loader reads its files as
// YamlDocs): each path once, as opened, in the order first opened. Nested logs all see the files.
class FileLog {
 public:
  FileLog() : outer_(innermost()) { innermost() = this; }
  ~FileLog() { innermost() = outer_; }
  FileLog(const FileLog&) = delete;
  FileLog& operator=(const FileLog&) = delete;
  const std::vector<std::string>& files() const { return files_; }
  static void opened(const std::string& path) {
    for (FileLog* log = innermost(); log != nullptr; log = log->outer_) {
      if (std::find(log->files_.begin(), log->files_.end(), path) == log->files_.end()) log->files_.push_back(path);
    }
  }

 private:
  static FileLog*& innermost() {
    thread_local FileLog* log = nullptr;
    return log;
  }
  FileLog* outer_;
  std::vector<std::string> files_;
};

// One YAML document and where it came from; every accessor throws ConfigError naming file and key.
class YamlDoc {
 public:
  explicit YamlDoc(const std::string& path) : path_(path) {
    FileLog::opened(path);
    std::ifstream f(path);
    if (!f) throw ConfigError(path + ": cannot open file");
    try {
      root_ = YAML::LoadFile(path);
    } catch (const YAML::Exception& e) {
      std::ostringstream os;
      os << path << ":" << e.mark.line + 1 << ":" << e.mark.column + 1 << ": YAML syntax error: " << e.msg;
      throw ConfigError(os.str());
    }
    if (!root_.IsMap())
      throw ConfigError(path + ": expected a mapping of keys at the top level, got " + kind_of(root_));
    refuse_duplicate_keys(root_, "");
  }
  // A document made in memory (a campaign's drawn fault); `name` stands for its file in messages.
  YamlDoc(std::string name, const YAML::Node& root) : path_(std::move(name)), root_(root) {}

  const YAML::Node& root() const { return root_; }
  const std::string& path() const { return path_; }

  [[noreturn]] void fail(const std::string& key, const std::string& expected, const YAML::Node& got) const {
    throw ConfigError(path_ + ": key '" + key + "': expected " + expected + ", got " + kind_of(got));
  }
  [[noreturn]] void fail_msg(const std::string& key, const std::string& msg) const {
    throw ConfigError(path_ + ": key '" + key + "': " + msg);
  }

  YAML::Node child(const YAML::Node& map, const std::string& prefix, const std::string& key) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined()) throw ConfigError(path_ + ": key '" + join(prefix, key) + "' is missing");
    return n;
  }

  static std::string join(const std::string& prefix, const std::string& key) {
    return prefix.empty() ? key : prefix + "." + key;
  }

  // A mapping key as a name. A key that is itself a list or a mapping ("? [a, b]: 1", "{[]: 1}")
  // is refused here: yaml-cpp's as<std::string>() would throw its own exception instead.
  std::string key_name(const YAML::Node& key, const std::string& prefix) const {
    if (key.IsScalar() || key.IsNull()) return key.as<std::string>();
    throw ConfigError(path_ + ": " +
                      (prefix.empty() ? std::string("a top-level key") : "a key under '" + prefix + "'") + " is " +
                      kind_of(key) + ", expected a plain name");
  }

  // yaml-cpp keeps both entries of a key written twice and answers lookups with the first: the
  // second would be silently ignored. Refused anywhere in the document.
  void refuse_duplicate_keys(const YAML::Node& n, const std::string& prefix) const {
    if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) refuse_duplicate_keys(n[i], prefix + "[" + std::to_string(i) + "]");
      return;
    }
    if (!n.IsMap()) return;
    std::vector<std::string> seen;
    for (const auto& kv : n) {
      const std::string k = key_name(kv.first, prefix);
      if (std::find(seen.begin(), seen.end(), k) != seen.end()) {
        throw ConfigError(path_ + ": key '" + join(prefix, k) + "' appears twice");
      }
      seen.push_back(k);
      refuse_duplicate_keys(kv.second, join(prefix, k));
    }
  }

  // Rejects keys the schema does not know (typos would otherwise be silently ignored).
  void only_keys(const YAML::Node& map, const std::string& prefix, const std::vector<std::string>& known) const {
    for (const auto& kv : map) {
      const std::string k = key_name(kv.first, prefix);
      if (std::find(known.begin(), known.end(), k) == known.end()) {
        throw ConfigError(path_ + ": key '" + join(prefix, k) +
                          "' is not known here (known keys: " + comma_list(known) + ")");
      }
    }
  }

  double to_number(const YAML::Node& n, const std::string& full_key) const {
    if (!n.IsScalar()) fail(full_key, "a number", n);
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(full_key, "a number", n);
    }
    if (!std::isfinite(v)) fail(full_key, "a finite number", n);
    return v;
  }
  // A number with a bound; any failure (not a number, not finite, out of bound) states the whole expectation.
  template <class Ok>
  double bounded(const YAML::Node& map, const std::string& prefix, const std::string& key, const std::string& expected,
                 Ok ok) const {
    const YAML::Node n = child(map, prefix, key);
    const std::string full = join(prefix, key);
    if (!n.IsScalar()) fail(full, expected, n);
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(full, expected, n);
    }
    if (!std::isfinite(v) || !ok(v)) fail(full, expected, n);
    return v;
  }
  // A whole number in [min_value, max_value]; max_value kNoUpperBound is stated as ">= min_value".
  long long integer(const YAML::Node& map, const std::string& prefix, const std::string& key, long long min_value,
                    long long max_value) const {
    const YAML::Node n = child(map, prefix, key);
    const std::string full = join(prefix, key);
    const std::string expected = max_value == kNoUpperBound ? "a whole number >= " + std::to_string(min_value)
                                                            : "a whole number in [" + std::to_string(min_value) + ", " +
                                                                  std::to_string(max_value) + "]";
    if (!n.IsScalar()) fail(full, expected, n);
    long long v = 0;
    try {
      v = n.as<long long>();
    } catch (const YAML::Exception&) {
      fail(full, expected, n);
    }
    if (v < min_value || v > max_value) fail(full, expected, n);
    return v;
  }
  static constexpr long long kNoUpperBound = schema::kMaxInteger;
  bool boolean(const YAML::Node& map, const std::string& prefix, const std::string& key) const {
    const YAML::Node n = child(map, prefix, key);
    if (!n.IsScalar()) fail(join(prefix, key), "true or false", n);
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(join(prefix, key), "true or false", n);
    }
  }
  std::string string(const YAML::Node& map, const std::string& prefix, const std::string& key) const {
    const YAML::Node n = child(map, prefix, key);
    if (!n.IsScalar() || n.Scalar().empty()) fail(join(prefix, key), "a non-empty string", n);
    return n.Scalar();
  }
  // A name, one of `options`, at `full_key`.
  std::string name_of(const YAML::Node& n, const std::string& full_key, const std::vector<std::string>& options) const {
    if (n.IsScalar() && std::find(options.begin(), options.end(), n.Scalar()) != options.end()) return n.Scalar();
    fail(full_key, "one of " + comma_list(options), n);
  }
  std::string one_of(const YAML::Node& map, const std::string& prefix, const std::string& key,
                     const std::vector<std::string>& options) const {
    std::string v = string(map, prefix, key);
    if (std::find(options.begin(), options.end(), v) != options.end()) return v;
    fail(join(prefix, key), "one of " + comma_list(options), map[key]);
  }
  YAML::Node mapping(const YAML::Node& map, const std::string& prefix, const std::string& key) const {
    const YAML::Node n = child(map, prefix, key);
    if (!n.IsMap()) fail(join(prefix, key), "a mapping", n);
    return n;
  }
  // A list of exactly n finite numbers.
  std::vector<double> numbers(const YAML::Node& map, const std::string& prefix, const std::string& key,
                              std::size_t n) const {
    const YAML::Node list = child(map, prefix, key);
    const std::string full = join(prefix, key);
    if (!list.IsSequence() || list.size() != n) fail(full, "a list of " + std::to_string(n) + " numbers", list);
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = to_number(list[i], full + "[" + std::to_string(i) + "]");
    return v;
  }
  // A rows x cols matrix written as a list of rows; its entries row by row.
  std::vector<double> matrix_entries(const YAML::Node& map, const std::string& prefix, const std::string& key,
                                     std::size_t rows, std::size_t cols) const {
    const YAML::Node n = child(map, prefix, key);
    const std::string full = join(prefix, key);
    const std::string shape = "a " + std::to_string(rows) + "x" + std::to_string(cols) + " matrix (a list of " +
                              std::to_string(rows) + " rows of " + std::to_string(cols) + " numbers)";
    if (!n.IsSequence() || n.size() != rows) fail(full, shape, n);
    std::vector<double> m;
    for (std::size_t i = 0; i < rows; ++i) {
      const YAML::Node row = n[i];
      const std::string rk = full + "[" + std::to_string(i) + "]";
      if (!row.IsSequence() || row.size() != cols) {
        fail(rk, "a row of " + std::to_string(cols) + " numbers (the whole key must be " + shape + ")", row);
      }
      for (std::size_t j = 0; j < cols; ++j) m.push_back(to_number(row[j], rk + "[" + std::to_string(j) + "]"));
    }
    return m;
  }
  static std::string comma_list(const std::vector<std::string>& items) {
    std::string list;
    for (const auto& i : items) list += (list.empty() ? "" : ", ") + i;
    return list;
  }

 private:
  std::string path_;
  YAML::Node root_;
};

}  // namespace fcs::config::detail
