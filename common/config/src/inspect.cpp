// fcs-config's questions to the loaders: is this file good, what is the validated value of a key.
#include "fcs/config/loader.hpp"
#include "fcs/config/schema.hpp"

#include "validate.hpp"

#include <string>

namespace fcs::config::schema {

namespace {

std::string joined(const std::vector<double>& v, std::size_t from, std::size_t to) {
  std::string out;
  for (std::size_t i = from; i < to; ++i) out += (i == from ? "" : " ") + detail::shortest(v[i]);
  return out;
}

std::string text_of(const Key& k, const detail::Value& v, const std::string& where) {
  switch (k.type) {
    case Type::kNumber:
      return detail::shortest(v.number);
    case Type::kInteger:
      return std::to_string(v.integer);
    case Type::kBool:
      return v.flag ? "true" : "false";
    case Type::kString:
    case Type::kEnum:
    case Type::kPreset:
    case Type::kFile:
      return v.text;
    case Type::kNames: {
      std::string out;
      for (const std::string& n : v.names) out += (out.empty() ? "" : " ") + n;
      return out;
    }
    case Type::kVector:
      return joined(v.numbers, 0, v.numbers.size());
    case Type::kMatrix: {
      std::string out;
      for (std::size_t r = 0; r < k.rows; ++r) {
        out += (r == 0 ? "" : "; ") + joined(v.numbers, r * k.cols, (r + 1) * k.cols);
      }
      return out;
    }
    case Type::kSection:
    case Type::kNamedSections:
    case Type::kMapOf:
      throw ConfigError(where + " is a section: ask for one of its keys");
    case Type::kDistribution: {
      // "uniform 0.5 1.5", "normal MEAN SIGMA MIN MAX", "choice a b", "fixed 2"
      std::string out = v.distribution;
      const auto add = [&out](const std::string& x) { out += " " + x; };
      if (v.distribution == "normal") {
        for (double x : {v.mean, v.sigma}) add(detail::shortest(x));
      }
      if (v.distribution == "uniform" || v.distribution == "normal") {
        for (double x : {v.min, v.max}) add(detail::shortest(x));
      } else if (!v.names.empty()) {
        for (const std::string& n : v.names) add(n);
      } else if (v.distribution == "fixed") {
        add(detail::shortest(v.number));
      } else {
        for (double x : v.numbers) add(detail::shortest(x));
      }
      return out;
    }
    case Type::kList:
      throw ConfigError(where + " is a list of " + std::to_string(v.count) + " entries: ask for " + k.path +
                        "[<i>].<key>");
    case Type::kValue: {
      if (v.node.IsScalar()) return v.node.Scalar();
      std::string out;
      for (std::size_t i = 0; i < v.node.size(); ++i) out += (i == 0 ? "" : " ") + v.node[i].Scalar();
      return out;
    }
  }
  return "";
}

}  // namespace

void check_file(FileKind kind, const std::string& path) { file_schema(kind).load(path); }

std::vector<std::string> values_of(FileKind kind, const std::string& path, const std::vector<std::string>& keys) {
  check_file(kind, path);
  const FileSchema& s = file_schema(kind);
  const detail::YamlDoc doc(path);
  const detail::Values values = detail::validate(doc, s);
  std::vector<std::string> out;
  const std::string file_key = path + ": key '";
  for (const std::string& key : keys) {
    const std::string where = file_key + key + "'";
    const Key* k = find_key(s, key);
    if (k == nullptr) throw ConfigError(where + " is not a key of " + s.name + " files (docs/CONFIG.md lists them)");
    if (!values.has(key)) {
      throw ConfigError(where + " is not set (optional without a default, or left out by this file's choices)");
    }
    out.push_back(text_of(*k, values.at(key), where));
  }
  return out;
}

}  // namespace fcs::config::schema
