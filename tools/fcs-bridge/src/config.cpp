#include "fcs/bridge/config.hpp"

#include "fcs/config/loader.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <set>

namespace fcs::bridge {

namespace {

using config::ConfigError;

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {
    std::ifstream f(path_);
    if (!f) throw ConfigError(path_ + ": cannot open file");
    try {
      root_ = YAML::LoadFile(path_);
    } catch (const YAML::Exception& e) {
      throw ConfigError(path_ + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
    }
    if (!root_.IsMap()) throw ConfigError(path_ + ": expected a mapping of keys at the top level");
  }
  const YAML::Node& root() const { return root_; }

  // The keys of `map` are exactly `keys` (each once).
  void exactly(const YAML::Node& map, const std::string& prefix, std::initializer_list<const char*> keys) const {
    std::set<std::string> seen;
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) throw ConfigError(path_ + ": a key under '" + prefix + "' is not a plain name");
      const std::string k = kv.first.Scalar();
      bool known = false;
      for (const char* want : keys) known = known || k == want;
      if (!known) throw ConfigError(path_ + ": unknown key '" + join(prefix, k) + "'");
      if (!seen.insert(k).second) throw ConfigError(path_ + ": key '" + join(prefix, k) + "' is given twice");
    }
    for (const char* want : keys) {
      if (!seen.count(want)) throw ConfigError(path_ + ": key '" + join(prefix, want) + "' is missing");
    }
  }

  YAML::Node mapping(const YAML::Node& map, const std::string& prefix, const char* key) const {
    const YAML::Node n = map[key];
    if (!n.IsMap()) throw ConfigError(path_ + ": key '" + join(prefix, key) + "': expected a mapping");
    return n;
  }

  double positive(const YAML::Node& map, const std::string& prefix, const char* key) const {
    const YAML::Node n = map[key];
    const std::string text = n.IsScalar() ? n.Scalar() : "";
    double v = std::numeric_limits<double>::quiet_NaN();
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v) || v <= 0.0) {
      throw ConfigError(path_ + ": key '" + join(prefix, key) + "': expected a positive number, got '" + text + "'");
    }
    return v;
  }

  std::size_t count(const YAML::Node& map, const std::string& prefix, const char* key) const {
    const double v = positive(map, prefix, key);
    if (v != std::floor(v) || v > 1e12) {
      throw ConfigError(path_ + ": key '" + join(prefix, key) + "': expected a whole number >= 1, got '" +
                        map[key].Scalar() + "'");
    }
    return static_cast<std::size_t>(v);
  }

 private:
  static std::string join(const std::string& prefix, const std::string& key) {
    return prefix.empty() ? key : prefix + "." + key;
  }
  std::string path_;
  YAML::Node root_;
};

std::string number_text(double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::string("nan");
}

}  // namespace

BridgeConfig load_bridge_config(const std::string& path) {
  Reader r(path);
  const YAML::Node& root = r.root();
  r.exactly(root, "",
            {"bus_queue_max_samples", "client_queue_max_messages", "client_queue_max_bytes", "socket_buffer_max_bytes",
             "socket_send_buffer_bytes", "dispatch_period_ms", "time_period_ms", "drop_status_period_ms",
             "stall_report_ms", "dashboard"});
  BridgeConfig c;
  c.source_file = path;
  c.bus_queue_max_samples = r.count(root, "", "bus_queue_max_samples");
  c.client_queue_max_messages = r.count(root, "", "client_queue_max_messages");
  c.client_queue_max_bytes = r.count(root, "", "client_queue_max_bytes");
  c.socket_buffer_max_bytes = r.count(root, "", "socket_buffer_max_bytes");
  c.socket_send_buffer_bytes = r.count(root, "", "socket_send_buffer_bytes");
  c.dispatch_period_ms = r.positive(root, "", "dispatch_period_ms");
  c.time_period_ms = r.positive(root, "", "time_period_ms");
  c.drop_status_period_ms = r.positive(root, "", "drop_status_period_ms");
  c.stall_report_ms = r.positive(root, "", "stall_report_ms");
  const YAML::Node d = r.mapping(root, "", "dashboard");
  r.exactly(d, "dashboard",
            {"redraw_rate_hz", "table_refresh_hz", "history_s", "line_gap_s", "rate_window_s", "status_alive_timeout_s",
             "events_shown"});
  c.dashboard.redraw_rate_hz = r.positive(d, "dashboard", "redraw_rate_hz");
  c.dashboard.table_refresh_hz = r.positive(d, "dashboard", "table_refresh_hz");
  c.dashboard.history_s = r.positive(d, "dashboard", "history_s");
  c.dashboard.line_gap_s = r.positive(d, "dashboard", "line_gap_s");
  c.dashboard.rate_window_s = r.positive(d, "dashboard", "rate_window_s");
  c.dashboard.status_alive_timeout_s = r.positive(d, "dashboard", "status_alive_timeout_s");
  c.dashboard.events_shown = r.count(d, "dashboard", "events_shown");
  return c;
}

std::string default_bridge_config_path(const std::string& services_config_path) {
  return (std::filesystem::absolute(services_config_path).parent_path() / "bridge.yaml").lexically_normal().string();
}

std::map<std::string, std::string> dashboard_metadata(const DashboardConfig& d) {
  return {{"dashboard.redraw_rate_hz", number_text(d.redraw_rate_hz)},
          {"dashboard.table_refresh_hz", number_text(d.table_refresh_hz)},
          {"dashboard.history_s", number_text(d.history_s)},
          {"dashboard.line_gap_s", number_text(d.line_gap_s)},
          {"dashboard.rate_window_s", number_text(d.rate_window_s)},
          {"dashboard.status_alive_timeout_s", number_text(d.status_alive_timeout_s)},
          {"dashboard.events_shown", std::to_string(d.events_shown)}};
}

}  // namespace fcs::bridge
