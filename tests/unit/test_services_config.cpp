// config/services.yaml and its loader: values with units in their names, errors naming file, key and
// expectation.
#include "fcs/config/services.hpp"

#include "test_support.hpp"

#include <fstream>
#include <regex>

namespace fcs::config {
namespace {

std::string services_yaml() { return (test::config_dir() / "services.yaml").string(); }

// The shipped file with `key: value` replaced (or the line dropped when value is empty), written
// into dir next to a qos/ directory so that qos_profiles_file resolves.
std::string variant(const test::TempDir& dir, const std::string& key, const std::string& value) {
  std::ifstream in(services_yaml());
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::regex line("(^|\\n)(\\s*)" + key + ":[^\\n]*");
  text = std::regex_replace(text, line, value.empty() ? "$1" : "$1$2" + key + ": " + value,
                            std::regex_constants::format_first_only);
  std::filesystem::create_directories(dir.path() / "qos");
  std::filesystem::copy_file(test::config_dir() / "qos" / "fcs_profiles.xml", dir.path() / "qos" / "fcs_profiles.xml",
                             std::filesystem::copy_options::overwrite_existing);
  const std::string path = (dir.path() / "services.yaml").string();
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& path) {
  try {
    load_services_config(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ServicesConfig, LoadsTheShippedFile) {
  const ServicesConfig c = load_services_config(services_yaml());
  EXPECT_TRUE(std::filesystem::is_regular_file(c.qos_profiles_file)) << c.qos_profiles_file;
  EXPECT_EQ(std::filesystem::path(c.qos_profiles_file).filename(), "fcs_profiles.xml");
  EXPECT_GT(c.status_period_ms, 0.0);
  EXPECT_GT(c.lockstep_step_timeout_ms, 0.0);
  EXPECT_GE(c.failsafe_hold_ms, 0.0);
  // A service must publish its status well inside the 2 s liveliness lease of the QoS profile.
  EXPECT_LT(c.status_period_ms, 1000.0);
  // Physical plausibility bounds, not tracking limits: the paper's surfaces travel at most 60 deg.
  EXPECT_GE(c.limits.angle_abs_max_rad, 60.0 * kRadPerDeg);
  EXPECT_GT(c.launch.stop_timeout_s * 1e3, c.final_status_ack_timeout_ms);
  // Realtime services run SCHED_FIFO (a valid Linux priority), below the kernel's own RT threads (50+).
  EXPECT_GE(c.realtime_fifo_priority, 1);
  EXPECT_LT(c.realtime_fifo_priority, 50);
}

TEST(ServicesConfig, DefaultPathIsNextToTheScenarioDirectories) {
  EXPECT_EQ(default_services_config_path("/x/config/scenarios/paper-none.yaml"), "/x/config/services.yaml");
  // A bare file name is in the working directory, whose parent holds services.yaml.
  const auto cwd = std::filesystem::current_path();
  EXPECT_EQ(default_services_config_path("paper-none.yaml"),
            (cwd.parent_path() / "services.yaml").lexically_normal().string());
}

TEST(ServicesConfig, MissingFileNamesIt) {
  const std::string e = error_of("/nonexistent/services.yaml");
  EXPECT_NE(e.find("/nonexistent/services.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("cannot open"), std::string::npos) << e;
}

TEST(ServicesConfig, MissingKeyNamesFileAndKey) {
  test::TempDir dir("services_missing");
  const std::string path = variant(dir, "failsafe_hold_ms", "");
  const std::string e = error_of(path);
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("'failsafe_hold_ms' is missing"), std::string::npos) << e;
}

TEST(ServicesConfig, BadValuesSayWhatWasExpected) {
  test::TempDir dir("services_bad");
  EXPECT_NE(error_of(variant(dir, "lockstep_step_timeout_ms", "-5")).find("expected a finite number > 0"),
            std::string::npos);
  EXPECT_NE(
      error_of(variant(dir, "failsafe_hold_ms", "soon")).find("key 'failsafe_hold_ms': expected a finite number >= 0"),
      std::string::npos);
  EXPECT_NE(error_of(variant(dir, "default_domain_id", "300")).find("expected a whole number in [0, 232]"),
            std::string::npos);
  EXPECT_NE(error_of(variant(dir, "angle_abs_max_rad", ".nan")).find("sample_limits.angle_abs_max_rad"),
            std::string::npos);
  EXPECT_NE(error_of(variant(dir, "stop_timeout_s", "0.5")).find("must exceed final_status_ack_timeout_ms"),
            std::string::npos);
}

// The hot-standby controller's ownership strengths (fcs/virtual_command, EXCLUSIVE ownership).
TEST(ServicesConfig, ControllerStrengths) {
  const ServicesConfig c = load_services_config(services_yaml());
  EXPECT_GE(c.controller.ownership_strength_standby, 1);
  EXPECT_GT(c.controller.ownership_strength_primary, c.controller.ownership_strength_standby);
  EXPECT_GE(c.controller.weight_log_period_steps, 1);

  test::TempDir dir("services_controller");
  const auto expect_error = [&](const std::string& key, const std::string& value, const std::string& message) {
    const std::string path = variant(dir, key, value);
    const std::string e = error_of(path);
    EXPECT_NE(e.find(path + ": "), std::string::npos) << key << ": " << value << " -> " << e;
    EXPECT_NE(e.find(message), std::string::npos) << key << ": " << value << " -> " << e;
  };
  // 0 is the DDS default strength: any writer left unconfigured would tie with it.
  expect_error("ownership_strength_standby", "0",
               "key 'controller.ownership_strength_standby': expected a whole number >= 1, got '0'");
  expect_error("ownership_strength_primary", "-3",
               "key 'controller.ownership_strength_primary': expected a whole number >= 1, got '-3'");
  expect_error("ownership_strength_primary", "strong",
               "key 'controller.ownership_strength_primary': expected a whole number >= 1, got 'strong'");
  expect_error("ownership_strength_primary", "12.5",
               "key 'controller.ownership_strength_primary': expected a whole number >= 1, got '12.5'");
  // The standby must never outrank the primary, nor tie with it.
  expect_error("ownership_strength_primary", "5",
               "key 'controller.ownership_strength_primary': must exceed controller.ownership_strength_standby (10), "
               "or the standby's commands would outrank the primary's");
  expect_error("ownership_strength_primary", "10", "must exceed controller.ownership_strength_standby (10)");
  expect_error("weight_log_period_steps", "0",
               "key 'controller.weight_log_period_steps': expected a whole number >= 1, got '0'");
  expect_error("ownership_strength_standby", "", "key 'controller.ownership_strength_standby' is missing");
  expect_error("weight_log_period_steps", "500\n  strength: 3",
               "key 'controller.strength' is not known here (known keys: ownership_strength_primary, "
               "ownership_strength_standby, weight_log_period_steps)");
}

TEST(ServicesConfig, UnknownKeysAreRefused) {
  test::TempDir dir("services_unknown");
  const std::string e = error_of(variant(dir, "status_period_ms", "200\ndeadline_msec: 5"));
  EXPECT_NE(e.find("'deadline_msec' is not known here"), std::string::npos) << e;
}

TEST(ServicesConfig, MissingQosFileIsNamed) {
  test::TempDir dir("services_qos");
  const std::string e = error_of(variant(dir, "qos_profiles_file", "qos/none.xml"));
  EXPECT_NE(e.find("qos_profiles_file"), std::string::npos) << e;
  EXPECT_NE(e.find("none.xml"), std::string::npos) << e;
}

}  // namespace
}  // namespace fcs::config
