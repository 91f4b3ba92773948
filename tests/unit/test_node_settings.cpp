// One source of the nodes' settings: what ClosedLoop (fcs-sim, campaigns, benches) and the nodes run
// with is config/services.yaml's, read here straight from the file; NodeSettings itself holds none.
#include "fcs/config/node_settings.hpp"
#include "fcs/loop/closed_loop.hpp"
#include "test_support.hpp"

#include <yaml-cpp/yaml.h>

namespace fcs::test {
namespace {

// The node's side of every setting, with the services.yaml key it comes from.
struct Setting {
  const char* key;
  double (*of)(const node::NodeSettings&);
};
const std::vector<Setting>& settings_and_keys() {
  static const std::vector<Setting> all = {
      {"match_timeout_s", [](const node::NodeSettings& s) { return s.match_timeout_s; }},
      {"lockstep_step_timeout_ms", [](const node::NodeSettings& s) { return s.lockstep_step_timeout_ms; }},
      {"finish_timeout_ms", [](const node::NodeSettings& s) { return s.finish_timeout_ms; }},
      {"failsafe_hold_ms", [](const node::NodeSettings& s) { return s.failsafe_hold_ms; }},
      {"surface_state_hold_after_ms", [](const node::NodeSettings& s) { return s.surface_state_hold_after_ms; }},
      {"input_gap_log_limit", [](const node::NodeSettings& s) { return double(s.input_gap_log_limit); }},
      {"input_gap_event_limit", [](const node::NodeSettings& s) { return double(s.input_gap_event_limit); }},
      {"controller.weight_log_period_steps",
       [](const node::NodeSettings& s) { return double(s.weight_log_period_steps); }},
      {"statistics.quantile_relative_error", [](const node::NodeSettings& s) { return s.quantile_relative_error; }},
      {"statistics.latency_window_steps", [](const node::NodeSettings& s) { return double(s.latency_window_steps); }},
  };
  return all;
}

double shipped_value(const std::string& dotted) {
  YAML::Node n = YAML::LoadFile((config_dir() / "services.yaml").string());
  std::string rest = dotted;
  for (std::size_t dot; (dot = rest.find('.')) != std::string::npos; rest = rest.substr(dot + 1))
    n = n[rest.substr(0, dot)];
  return n[rest].as<double>();
}

TEST(OneSourceOfNodeSettings, ClosedLoopAndTheNodesRunWithTheShippedServicesYaml) {
  const std::string path = scenario_path("paper-deadzone");
  const Scenario s = config::load_scenario(path);
  // As fcs-sim builds its loop: the services config beside the scenario.
  const ClosedLoop loop(s, config::node_settings_for(path));
  for (const Setting& x : settings_and_keys()) {
    EXPECT_EQ(x.of(loop.settings()), shipped_value(x.key)) << x.key << ": ClosedLoop";
    EXPECT_EQ(x.of(shipped_settings()), shipped_value(x.key)) << x.key << ": the node tests' settings";
  }
  EXPECT_FALSE(loop.settings().standby_controller);
  // A default NodeSettings is all zero: no value of its own that could differ from the file.
  const node::NodeSettings none;
  for (const Setting& x : settings_and_keys()) EXPECT_EQ(x.of(none), 0.0) << x.key;
}

}  // namespace
}  // namespace fcs::test
