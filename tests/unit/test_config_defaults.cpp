// One source of defaults: what the code runs with is what the shipped config/services.yaml (and
// config/bridge.yaml) says, field by field, and the schema's defaults for optional keys are the
// shipped values, so that a file without them runs the same. The structs hold no defaults of
// their own: a default-constructed one is all zeros, not a second set of values.
#include "fcs/config/bridge.hpp"
#include "fcs/config/schema.hpp"
#include "fcs/config/services.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace fcs::config {
namespace {

namespace fs = std::filesystem;
using schema::FileKind;
using schema::Key;
using schema::Type;

std::string shipped(const char* name) { return (test::config_dir() / name).string(); }

// The shipped file's own text for a dotted key, read with yaml-cpp alone.
YAML::Node raw(const YAML::Node& root, const std::string& path) {
  YAML::Node n = YAML::Clone(root);
  std::size_t from = 0;
  while (true) {
    const auto dot = path.find('.', from);
    n.reset(n[path.substr(from, dot == std::string::npos ? std::string::npos : dot - from)]);
    if (dot == std::string::npos) return n;
    from = dot + 1;
  }
}

// Every key of a kind that fills a field (sections and keys without a binding aside).
std::vector<std::string> bound_keys(FileKind kind) {
  std::vector<std::string> out;
  for (const Key& k : schema::file_schema(kind).keys) {
    if (k.binding != nullptr) out.push_back(k.path);
  }
  return out;
}

// Each key of the services file and the field the code reads it into, written out here so that a
// binding to the wrong field, or a field the file does not set, shows.
std::vector<std::pair<std::string, double>> services_fields(const ServicesConfig& c) {
  return {
      {"default_domain_id", c.default_domain_id},
      {"status_period_ms", c.status_period_ms},
      {"match_timeout_s", c.match_timeout_s},
      {"lockstep_step_timeout_ms", c.lockstep_step_timeout_ms},
      {"finish_timeout_ms", c.finish_timeout_ms},
      {"final_status_ack_timeout_ms", c.final_status_ack_timeout_ms},
      {"failsafe_hold_ms", c.failsafe_hold_ms},
      {"fault_ack_timeout_s", c.fault_ack_timeout_s},
      {"fault_settle_ms", c.fault_settle_ms},
      {"fault_delivery_timeout_ms", c.fault_delivery_timeout_ms},
      {"rejection_log_limit", c.rejection_log_limit},
      {"input_gap_log_limit", c.input_gap_log_limit},
      {"input_gap_event_limit", c.input_gap_event_limit},
      {"silence_confirm_ms", c.silence_confirm_ms},
      {"surface_state_hold_after_ms", c.surface_state_hold_after_ms},
      {"realtime_fifo_priority", c.realtime_fifo_priority},
      {"sample_limits.angle_abs_max_rad", c.limits.angle_abs_max_rad},
      {"sample_limits.rate_abs_max_rad_s", c.limits.rate_abs_max_rad_s},
      {"sample_limits.angular_acceleration_abs_max_rad_s2", c.limits.angular_acceleration_abs_max_rad_s2},
      {"controller.ownership_strength_primary", c.controller.ownership_strength_primary},
      {"controller.ownership_strength_standby", c.controller.ownership_strength_standby},
      {"controller.weight_log_period_steps", c.controller.weight_log_period_steps},
      {"launch.exit_timeout_s", c.launch.exit_timeout_s},
      {"launch.stop_timeout_s", c.launch.stop_timeout_s},
      {"launch.discovery_server_start_timeout_s", c.launch.discovery_server_start_timeout_s},
      {"launch.restart_limit", static_cast<double>(c.launch.restart_limit)},
      {"launch.restart_backoff_ms", c.launch.restart_backoff_ms},
      {"launch.waiting_report_period_s", static_cast<double>(c.launch.waiting_report_period_s)},
      {"statistics.quantile_relative_error", c.statistics.quantile_relative_error},
      {"statistics.latency_window_steps", static_cast<double>(c.statistics.latency_window_steps)},
      {"monitor.discovery_s", c.monitor.discovery_s},
      {"monitor.refresh_period_ms", c.monitor.refresh_period_ms},
      {"monitor.events_shown", c.monitor.events_shown},
      {"monitor.stale_after_ms", c.monitor.stale_after_ms},
      {"monitor.secure_wait_s", c.monitor.secure_wait_s},
      {"refly.part_angle_tolerance_deg", c.refly.part_angle_tolerance_deg},
      {"refly.part_rate_tolerance_deg_s", c.refly.part_rate_tolerance_deg_s},
  };
}

std::vector<std::pair<std::string, double>> bridge_fields(const BridgeConfig& c) {
  const DashboardConfig& d = c.dashboard;
  return {
      {"bus_queue_max_samples", static_cast<double>(c.bus_queue_max_samples)},
      {"client_queue_max_messages", static_cast<double>(c.client_queue_max_messages)},
      {"client_queue_max_bytes", static_cast<double>(c.client_queue_max_bytes)},
      {"socket_buffer_max_bytes", static_cast<double>(c.socket_buffer_max_bytes)},
      {"socket_send_buffer_bytes", static_cast<double>(c.socket_send_buffer_bytes)},
      {"dispatch_period_ms", c.dispatch_period_ms},
      {"time_period_ms", c.time_period_ms},
      {"drop_status_period_ms", c.drop_status_period_ms},
      {"stall_report_ms", c.stall_report_ms},
      {"dashboard.redraw_rate_hz", d.redraw_rate_hz},
      {"dashboard.table_refresh_hz", d.table_refresh_hz},
      {"dashboard.history_s", d.history_s},
      {"dashboard.line_gap_s", d.line_gap_s},
      {"dashboard.rate_window_s", d.rate_window_s},
      {"dashboard.status_alive_timeout_s", d.status_alive_timeout_s},
      {"dashboard.events_shown", static_cast<double>(d.events_shown)},
  };
}

// Every field equals the shipped file's number for its key, and every bound key has its field here.
void expect_fields_are_the_file(const std::vector<std::pair<std::string, double>>& fields, const std::string& file,
                                FileKind kind, std::size_t unlisted) {
  const YAML::Node root = YAML::LoadFile(file);
  for (const auto& [key, value] : fields) {
    const YAML::Node n = raw(root, key);
    ASSERT_TRUE(n.IsScalar()) << file << " has no " << key;
    EXPECT_EQ(value, n.as<double>()) << key << ": the code runs with " << value << ", " << file << " says "
                                     << n.Scalar();
  }
  const std::vector<std::string> bound = bound_keys(kind);
  EXPECT_EQ(bound.size(), fields.size() + unlisted) << "a key was added: list its field here";
  for (const auto& [key, value] : fields) {
    EXPECT_NE(std::find(bound.begin(), bound.end(), key), bound.end()) << key << " fills no field";
  }
}

TEST(OneSourceOfDefaults, ServicesConfigIsTheShippedFileFieldByField) {
  const ServicesConfig c = load_services_config(shipped("services.yaml"));
  expect_fields_are_the_file(services_fields(c), shipped("services.yaml"), FileKind::kServices, 1);
  // The one key that is not a number: the QoS file, resolved next to the services file.
  EXPECT_EQ(c.qos_profiles_file, (test::config_dir() / "qos" / "fcs_profiles.xml").lexically_normal().string());
}

TEST(OneSourceOfDefaults, BridgeConfigIsTheShippedFileFieldByField) {
  const BridgeConfig c = load_bridge_config(shipped("bridge.yaml"));
  expect_fields_are_the_file(bridge_fields(c), shipped("bridge.yaml"), FileKind::kBridge, 0);
}

// A struct made without the file holds nothing the code could run with by mistake.
TEST(OneSourceOfDefaults, TheStructsHoldNoValuesOfTheirOwn) {
  for (const auto& [key, value] : services_fields(ServicesConfig{})) EXPECT_EQ(value, 0.0) << key;
  for (const auto& [key, value] : bridge_fields(BridgeConfig{})) EXPECT_EQ(value, 0.0) << key;
}

// A copy of the shipped services.yaml with `drop` (whole lines, a section's too) removed.
std::string without(const test::TempDir& dir, const std::vector<std::string>& drop) {
  std::ifstream in(shipped("services.yaml"));
  std::stringstream out;
  std::string line, section;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(' ');
    const auto colon = line.find(':');
    if (first == std::string::npos || line[first] == '#' || colon == std::string::npos) {
      out << line << "\n";
      continue;
    }
    const std::string name = line.substr(first, colon - first);
    if (first == 0) section = name;
    const std::string path = first == 0 ? name : section + "." + name;
    const auto dropped = [&drop](const std::string& p) { return std::find(drop.begin(), drop.end(), p) != drop.end(); };
    if (!dropped(path) && !(first > 0 && dropped(section))) out << line << "\n";
  }
  fs::create_directories(dir.path() / "qos");
  fs::copy_file(test::config_dir() / "qos" / "fcs_profiles.xml", dir.path() / "qos" / "fcs_profiles.xml",
                fs::copy_options::overwrite_existing);
  const std::string path = (dir.path() / "services.yaml").string();
  std::ofstream(path) << out.str();
  return path;
}

// The schema's default of every optional key (and of the keys of an optional section) is the
// shipped value: leaving them all out of the file changes nothing the code runs with.
TEST(OneSourceOfDefaults, OptionalKeysDefaultToTheShippedValues) {
  std::vector<std::string> optional, all;
  for (const Key& k : schema::file_schema(FileKind::kServices).keys) {
    if (k.type != Type::kSection) all.push_back(k.path);
    if (k.required) continue;
    optional.push_back(k.path);
    if (k.type != Type::kSection) {
      ASSERT_FALSE(k.default_value.empty()) << k.path << ": an optional key of services.yaml needs a default";
      EXPECT_EQ(YAML::Load(k.default_value).as<double>(),
                raw(YAML::LoadFile(shipped("services.yaml")), k.path).as<double>())
          << k.path << ": the schema's default is not the shipped value";
    }
  }
  EXPECT_EQ(optional, (std::vector<std::string>{"fault_settle_ms", "fault_delivery_timeout_ms",
                                                "launch.discovery_server_start_timeout_s", "launch.restart_limit",
                                                "launch.restart_backoff_ms", "launch.waiting_report_period_s",
                                                "monitor", "monitor.stale_after_ms", "monitor.secure_wait_s", "refly",
                                                "refly.part_angle_tolerance_deg", "refly.part_rate_tolerance_deg_s"}));
  test::TempDir dir("defaults");
  const std::string bare = without(dir, optional);
  const YAML::Node b = YAML::LoadFile(bare);
  ASSERT_FALSE(b["monitor"].IsDefined());
  ASSERT_FALSE(b["fault_settle_ms"].IsDefined());
  ASSERT_FALSE(b["launch"]["discovery_server_start_timeout_s"].IsDefined());
  EXPECT_EQ(schema::values_of(FileKind::kServices, bare, all),
            schema::values_of(FileKind::kServices, shipped("services.yaml"), all));
  const ServicesConfig from_bare = load_services_config(bare);
  const ServicesConfig from_shipped = load_services_config(shipped("services.yaml"));
  const auto a = services_fields(from_bare), s = services_fields(from_shipped);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].second, s[i].second) << a[i].first;
}

}  // namespace
}  // namespace fcs::config
