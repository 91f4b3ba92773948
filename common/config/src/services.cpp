#include "fcs/config/services.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>

namespace fcs::config {

namespace {

namespace fs = std::filesystem;

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list of " + std::to_string(n.size());
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Undefined: break;
  }
  return "nothing";
}

// The services file, with accessors that throw ConfigError naming file, key and expectation.
class ServicesDoc {
 public:
  explicit ServicesDoc(const std::string& path) : path_(path) {
    std::ifstream f(path);
    if (!f) throw ConfigError(path + ": cannot open file");
    try {
      root_ = YAML::LoadFile(path);
    } catch (const YAML::Exception& e) {
      std::ostringstream os;
      os << path << ":" << e.mark.line + 1 << ":" << e.mark.column + 1 << ": YAML syntax error: " << e.msg;
      throw ConfigError(os.str());
    }
    if (!root_.IsMap()) throw ConfigError(path + ": expected a mapping of keys at the top level, got " + describe(root_));
  }
  const YAML::Node& root() const { return root_; }

  void only_keys(const YAML::Node& map, const std::string& prefix, std::initializer_list<const char*> known) const {
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      bool ok = false;
      std::string list;
      for (const char* c : known) {
        ok = ok || k == c;
        list += (list.empty() ? "" : ", ") + std::string(c);
      }
      if (!ok) throw ConfigError(path_ + ": key '" + join(prefix, k) + "' is not known here (known keys: " + list + ")");
    }
  }
  YAML::Node child(const YAML::Node& map, const std::string& prefix, const std::string& key) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined()) throw ConfigError(path_ + ": key '" + join(prefix, key) + "' is missing");
    return n;
  }
  YAML::Node mapping(const YAML::Node& map, const std::string& prefix, const std::string& key) const {
    const YAML::Node n = child(map, prefix, key);
    if (!n.IsMap()) fail(join(prefix, key), "a mapping", n);
    return n;
  }
  double positive(const YAML::Node& map, const std::string& prefix, const std::string& key) const {
    const YAML::Node n = child(map, prefix, key);
    const std::string full = join(prefix, key);
    double v = 0.0;
    if (!n.IsScalar()) fail(full, "a number > 0", n);
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(full, "a number > 0", n);
    }
    if (!std::isfinite(v) || !(v > 0.0)) fail(full, "a finite number > 0", n);
    return v;
  }
  double non_negative(const YAML::Node& map, const std::string& prefix, const std::string& key) const {
    const YAML::Node n = child(map, prefix, key);
    const std::string full = join(prefix, key);
    double v = 0.0;
    if (!n.IsScalar()) fail(full, "a number >= 0", n);
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(full, "a number >= 0", n);
    }
    if (!std::isfinite(v) || v < 0.0) fail(full, "a finite number >= 0", n);
    return v;
  }
  int integer(const YAML::Node& map, const std::string& prefix, const std::string& key, int min_value,
              int max_value) const {
    const YAML::Node n = child(map, prefix, key);
    const std::string full = join(prefix, key);
    const std::string expected =
        "a whole number in [" + std::to_string(min_value) + ", " + std::to_string(max_value) + "]";
    if (!n.IsScalar()) fail(full, expected, n);
    long long v = 0;
    try {
      v = n.as<long long>();
    } catch (const YAML::Exception&) {
      fail(full, expected, n);
    }
    if (v < min_value || v > max_value) fail(full, expected, n);
    return static_cast<int>(v);
  }
  std::string string(const YAML::Node& map, const std::string& prefix, const std::string& key) const {
    const YAML::Node n = child(map, prefix, key);
    if (!n.IsScalar() || n.Scalar().empty()) fail(join(prefix, key), "a non-empty string", n);
    return n.Scalar();
  }
  [[noreturn]] void fail(const std::string& key, const std::string& expected, const YAML::Node& got) const {
    throw ConfigError(path_ + ": key '" + key + "': expected " + expected + ", got " + describe(got));
  }
  [[noreturn]] void fail_msg(const std::string& key, const std::string& msg) const {
    throw ConfigError(path_ + ": key '" + key + "': " + msg);
  }

 private:
  static std::string join(const std::string& prefix, const std::string& key) {
    return prefix.empty() ? key : prefix + "." + key;
  }
  std::string path_;
  YAML::Node root_;
};

}  // namespace

ServicesConfig load_services_config(const std::string& path) {
  const ServicesDoc d(path);
  const YAML::Node& root = d.root();
  d.only_keys(root, "",
              {"qos_profiles_file", "default_domain_id", "status_period_ms", "match_timeout_s",
               "lockstep_step_timeout_ms", "finish_timeout_ms", "final_status_ack_timeout_ms", "failsafe_hold_ms", "rejection_log_limit",
               "sample_limits", "launch", "monitor"});

  ServicesConfig c;
  c.source_file = path;
  const fs::path qos = fs::path(path).parent_path() / d.string(root, "", "qos_profiles_file");
  if (!fs::is_regular_file(qos)) d.fail_msg("qos_profiles_file", "no such file: " + qos.string());
  c.qos_profiles_file = qos.lexically_normal().string();
  // DDS domain ids are 0..232 (the RTPS port mapping runs out above).
  c.default_domain_id = d.integer(root, "", "default_domain_id", 0, 232);
  c.status_period_ms = d.positive(root, "", "status_period_ms");
  c.match_timeout_s = d.positive(root, "", "match_timeout_s");
  c.lockstep_step_timeout_ms = d.positive(root, "", "lockstep_step_timeout_ms");
  c.finish_timeout_ms = d.positive(root, "", "finish_timeout_ms");
  c.final_status_ack_timeout_ms = d.positive(root, "", "final_status_ack_timeout_ms");
  c.failsafe_hold_ms = d.non_negative(root, "", "failsafe_hold_ms");
  c.rejection_log_limit = d.integer(root, "", "rejection_log_limit", 0, 1000000);

  const YAML::Node limits = d.mapping(root, "", "sample_limits");
  d.only_keys(limits, "sample_limits",
              {"angle_abs_max_rad", "rate_abs_max_rad_s", "angular_acceleration_abs_max_rad_s2"});
  c.limits.angle_abs_max_rad = d.positive(limits, "sample_limits", "angle_abs_max_rad");
  c.limits.rate_abs_max_rad_s = d.positive(limits, "sample_limits", "rate_abs_max_rad_s");
  c.limits.angular_acceleration_abs_max_rad_s2 =
      d.positive(limits, "sample_limits", "angular_acceleration_abs_max_rad_s2");

  const YAML::Node launch = d.mapping(root, "", "launch");
  d.only_keys(launch, "launch", {"exit_timeout_s", "stop_timeout_s"});
  c.launch.exit_timeout_s = d.positive(launch, "launch", "exit_timeout_s");
  c.launch.stop_timeout_s = d.positive(launch, "launch", "stop_timeout_s");
  if (!(c.launch.stop_timeout_s * 1e3 > c.final_status_ack_timeout_ms)) {
    d.fail_msg("launch.stop_timeout_s", "must exceed final_status_ack_timeout_ms, or services are killed while saying goodbye");
  }
  if (root["monitor"].IsDefined()) {
    const YAML::Node monitor = d.mapping(root, "", "monitor");
    d.only_keys(monitor, "monitor", {"discovery_s", "refresh_period_ms"});
    c.monitor.discovery_s = d.positive(monitor, "monitor", "discovery_s");
    c.monitor.refresh_period_ms = d.positive(monitor, "monitor", "refresh_period_ms");
  }
  return c;
}

std::string default_services_config_path(const std::string& scenario_path) {
  // Absolute first: for a bare file name ("paper-none.yaml") the parent of the parent is still "".
  const fs::path scenario = fs::absolute(scenario_path);
  return (scenario.parent_path().parent_path() / "services.yaml").lexically_normal().string();
}

}  // namespace fcs::config
