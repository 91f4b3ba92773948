// Config loader (fcs_config): every shipped scenario loads with the SPEC's numbers, and broken files
// are refused with a message that names the file, the key and what was expected.
#include "fcs/config/loader.hpp"
#include "fcs/design.hpp"
#include "fcs/scenario.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fcs {
namespace {

namespace fs = std::filesystem;
using config::ConfigError;
using config::load_scenario;

const char* const kScenarios[] = {"paper-none",          "paper-deadzone",          "paper-backlash",
                                  "paper-none-sign",     "paper-deadzone-sign",     "paper-backlash-sign",
                                  "paper-none-baseline", "paper-deadzone-baseline", "paper-backlash-baseline"};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

class ShippedScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedScenario, LoadsWithTheSpecNumbers) {
  const std::string name = GetParam();
  const std::string path = test::scenario_path(name);
  ASSERT_TRUE(fs::exists(path)) << path;
  Scenario s;
  try {
    s = load_scenario(path);
  } catch (const std::exception& e) {
    FAIL() << "loading " << path << ": " << e.what();
  }
  EXPECT_EQ(s.name, name);
  EXPECT_NE(s.source_file.find(name + ".yaml"), std::string::npos) << s.source_file;

  // Aircraft (SPEC §3).
  EXPECT_LE((s.aircraft.M - test::paper_M()).norm(), 1e-15);
  EXPECT_LE((s.aircraft.Z_gamma - test::paper_Z_gamma()).norm(), 1e-15);
  const auto lim = test::paper_limits();
  for (std::size_t i = 0; i < kSurfaces; ++i) {
    EXPECT_NEAR(s.aircraft.limits[i].position_min_rad, lim[i].position_min_rad, 1e-12) << kSurfaceNames[i];
    EXPECT_NEAR(s.aircraft.limits[i].position_max_rad, lim[i].position_max_rad, 1e-12) << kSurfaceNames[i];
    EXPECT_NEAR(s.aircraft.limits[i].rate_limit_rad_s, lim[i].rate_limit_rad_s, 1e-12) << kSurfaceNames[i];
  }
  EXPECT_TRUE(s.aircraft.uncertainty_enabled);
  EXPECT_TRUE(s.aircraft.disturbance_enabled);
  EXPECT_DOUBLE_EQ(s.aircraft.f_delta_gain, -0.12);
  EXPECT_DOUBLE_EQ(s.aircraft.f_delta_yaw_factor, 0.01);
  EXPECT_DOUBLE_EQ(s.aircraft.disturbance_gain_rad, 0.012);
  EXPECT_LE((s.aircraft.disturbance_weights - (SurfaceVector() << 0.35, 1.0, 0.1, 1.0, 0.0).finished()).norm(), 1e-15);

  // Actuator preset (A5).
  if (name.find("deadzone") != std::string::npos) {
    EXPECT_EQ(s.actuator.kind, NonlinearityKind::kDeadZone);
    EXPECT_DOUBLE_EQ(s.actuator.slope, 1.12);
    EXPECT_DOUBLE_EQ(s.actuator.deadzone_right_rad, 0.025);
    EXPECT_DOUBLE_EQ(s.actuator.deadzone_left_rad, 0.025);
  } else if (name.find("backlash") != std::string::npos) {
    EXPECT_EQ(s.actuator.kind, NonlinearityKind::kBacklash);
    EXPECT_DOUBLE_EQ(s.actuator.slope, 1.25);
    EXPECT_NEAR(s.actuator.backlash_right_rad, 1.0 / 57.3, 1e-15);
    EXPECT_NEAR(s.actuator.backlash_left_rad, -1.0 / 57.3, 1e-15);
    EXPECT_EQ(s.actuator.backlash_initial_output_rad, 0.0);
  } else {
    EXPECT_EQ(s.actuator.kind, NonlinearityKind::kNone);
    EXPECT_DOUBLE_EQ(s.actuator.slope, 1.0);
  }
  EXPECT_EQ(s.actuator.lag_time_constant_s, 0.0);  // A4

  // Allocator (A6) and controller (SPEC §6, A7-A9).
  EXPECT_EQ(s.allocator.kind, AllocatorKind::kPseudoInverse);
  EXPECT_EQ(s.allocator.B_diagonal, SurfaceVector::Ones());
  EXPECT_DOUBLE_EQ(s.controller.k1, 1.5);
  EXPECT_EQ(s.controller.J_diagonal, StateVector::Ones());
  EXPECT_LE(s.controller.max_riccati_relative_residual, 1e-9);
  if (ends_with(name, "-baseline")) {
    EXPECT_EQ(s.controller.kind, ControllerKind::kBaseline);
  } else {
    EXPECT_EQ(s.controller.kind, ControllerKind::kAdaptiveNn);
    const AdaptiveNnParameters& a = s.controller.adaptive;
    EXPECT_EQ(a.robust_term, ends_with(name, "-sign") ? RobustTerm::kSign : RobustTerm::kSaturation);
    EXPECT_DOUBLE_EQ(a.k2, 2.5);
    EXPECT_DOUBLE_EQ(a.adaptation_gain, 5.0);
    EXPECT_EQ(a.rbf_nodes, 64);
    EXPECT_DOUBLE_EQ(a.rbf_center_min, -2.5);
    EXPECT_DOUBLE_EQ(a.rbf_center_max, 4.0);
    EXPECT_DOUBLE_EQ(a.rbf_width_b, 0.25);
    if (a.robust_term == RobustTerm::kSaturation) {
      EXPECT_DOUBLE_EQ(a.boundary_layer_delta, 0.05);
    }
  }

  // Run (A10).
  EXPECT_DOUBLE_EQ(s.duration_s, 20.0);
  EXPECT_DOUBLE_EQ(s.step_s, 0.001);
  EXPECT_EQ(s.steps(), 20000);
  EXPECT_EQ(s.initial_state, StateVector::Zero());
  for (double t : {0.0, 5.9, 6.0, 6.5, 7.0, 10.0, 12.999, 13.0, 15.999, 16.0, 19.999}) {
    const AxisVector r = s.reference.evaluate(t);
    EXPECT_NEAR(r[0], (t >= 7.0 && t < 13.0) ? 5 * kRadPerDeg : 0.0, 1e-15) << "t = " << t;
    EXPECT_EQ(r[1], 0.0) << "t = " << t;
    EXPECT_NEAR(r[2], (t >= 6.0 && t < 16.0) ? 10 * kRadPerDeg : 0.0, 1e-15) << "t = " << t;
  }

  // What the design gets from it.
  const DesignParameters d = design_parameters(s);
  EXPECT_EQ(d.actuator_slope, s.actuator.slope);
  EXPECT_EQ(d.allocation_B_diagonal, s.allocator.B_diagonal);
  EXPECT_EQ(d.k1, s.controller.k1);
  EXPECT_EQ(d.J_diagonal, s.controller.J_diagonal);
}

INSTANTIATE_TEST_SUITE_P(All, ShippedScenario, ::testing::ValuesIn(kScenarios),
                         [](const ::testing::TestParamInfo<const char*>& p) {
                           std::string n = p.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST(ShippedPresets, LoadIndividually) {
  const fs::path c = test::config_dir();
  const AircraftModel m = config::load_aircraft((c / "aircraft" / "ice101.yaml").string());
  EXPECT_EQ(m.M, test::paper_M());
  const ActuatorPreset dz = config::load_actuator_preset((c / "actuators" / "deadzone.yaml").string());
  EXPECT_EQ(dz.kind, NonlinearityKind::kDeadZone);
  const AllocatorConfig pi = config::load_allocator((c / "allocators" / "pseudo_inverse.yaml").string());
  EXPECT_EQ(pi.kind, AllocatorKind::kPseudoInverse);
  const ControllerConfig b = config::load_controller((c / "controllers" / "baseline.yaml").string());
  EXPECT_EQ(b.kind, ControllerKind::kBaseline);
}

// ---------------------------------------------------------------- broken files

std::string read_file(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
void write_file(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::trunc);
  f << s;
}

// One broken file: in `file` (relative to config/), replace `from` by `to`; loading `scenario`
// must throw ConfigError naming `file`, the key `key`, and one of `expected` (what was expected).
struct BrokenCase {
  const char* label;
  const char* scenario;
  const char* file;
  const char* from;
  const char* to;
  const char* key;
  std::vector<const char*> expected;
};

std::ostream& operator<<(std::ostream& os, const BrokenCase& c) { return os << c.label; }

// The expected words are alternatives: a message need only contain one of them.
const std::vector<BrokenCase>& broken_cases() {
  static const std::vector<BrokenCase> cases = {
      // missing key
      {"missing_duration",
       "paper-none",
       "scenarios/paper-none.yaml",
       "duration_s: 20.0\n",
       "",
       "duration_s",
       {"missing", "required", "expected"}},
      {"missing_controller",
       "paper-none",
       "scenarios/paper-none.yaml",
       "controller: adaptive_nn\n",
       "",
       "controller",
       {"missing", "required", "expected"}},
      {"missing_slope",
       "paper-deadzone",
       "actuators/deadzone.yaml",
       "slope: 1.12",
       "",
       "slope",
       {"missing", "required", "expected"}},
      {"missing_k1",
       "paper-none",
       "controllers/adaptive_nn.yaml",
       "k1: 1.5",
       "",
       "k1",
       {"missing", "required", "expected"}},
      {"missing_disturbance_gain",
       "paper-none",
       "aircraft/ice101.yaml",
       "  gain_rad: 0.012\n",
       "",
       "gain_rad",
       {"missing", "required", "expected"}},
      // a misspelt key is not silently ignored
      {"unknown_key",
       "paper-none",
       "aircraft/ice101.yaml",
       "M_si:",
       "M_typo:",
       "M_typo",
       {"not known", "unknown", "M_si"}},
      // wrong type
      {"duration_is_text",
       "paper-none",
       "scenarios/paper-none.yaml",
       "duration_s: 20.0",
       "duration_s: twenty",
       "duration_s",
       {"number", "double", "numeric", "float", "real"}},
      {"slope_is_a_list",
       "paper-deadzone",
       "actuators/deadzone.yaml",
       "slope: 1.12",
       "slope: [1.12, 1.0]",
       "slope",
       {"number", "double", "numeric", "float", "scalar", "real"}},
      {"nodes_is_text",
       "paper-none",
       "controllers/adaptive_nn.yaml",
       "nodes: 64",
       "nodes: many",
       "nodes",
       {"integer", "int", "number"}},
      {"matrix_entry_is_text",
       "paper-none",
       "aircraft/ice101.yaml",
       "[-0.3,     0.3,     0.0,    -1.0,     1.0   ]",
       "[-0.3,     0.3,     zero,    -1.0,     1.0   ]",
       "Z_gamma_si",
       {"number", "double", "numeric", "float", "real"}},
      // matrix / vector of the wrong shape
      {"M_four_rows",
       "paper-none",
       "aircraft/ice101.yaml",
       "  - [ 0.0,    -0.8887, -0.0299,  0.0,    -0.0156 ]\n",
       "",
       "M_si",
       {"5x5", "5 x 5", "5×5", "5 rows", "5 by 5"}},
      {"M_short_row",
       "paper-none",
       "aircraft/ice101.yaml",
       "[-0.5971,  0.0,     0.0,    -0.5099,  0.0    ]",
       "[-0.5971,  0.0,     0.0,    -0.5099]",
       "M_si",
       {"5x5", "5 x 5", "5×5", "5 columns", "5 entries", "5 by 5", "5 values", "5 numbers"}},
      {"Z_gamma_six_columns",
       "paper-none",
       "aircraft/ice101.yaml",
       "[-0.0459, -0.0459, -0.0395, -0.0133, -0.0133]",
       "[-0.0459, -0.0459, -0.0395, -0.0133, -0.0133, 0.0]",
       "Z_gamma_si",
       {"5x5", "5 x 5", "5×5", "5 columns", "5 entries", "5 by 5", "5 values", "5 numbers"}},
      {"B_four_entries",
       "paper-none",
       "allocators/pseudo_inverse.yaml",
       "[1.0, 1.0, 1.0, 1.0, 1.0]",
       "[1.0, 1.0, 1.0, 1.0]",
       "weights_B",
       {"5"}},
      {"J_is_a_scalar",
       "paper-none",
       "controllers/adaptive_nn.yaml",
       "riccati_J_diagonal: [1, 1, 1, 1, 1]",
       "riccati_J_diagonal: 1",
       "riccati_J_diagonal",
       {"5", "list", "sequence", "array", "vector"}},
      // negative limits
      {"negative_rate_limit",
       "paper-none",
       "aircraft/ice101.yaml",
       "pitch_flap:   {position_min_deg: -30, position_max_deg: 30, rate_limit_deg_s: 50,",
       "pitch_flap:   {position_min_deg: -30, position_max_deg: 30, rate_limit_deg_s: -50,",
       "rate_limit_deg_s",
       {"positive", "> 0", ">= 0", ">0", "non-negative", "nonnegative", "negative"}},
      {"negative_dead_zone",
       "paper-deadzone",
       "actuators/deadzone.yaml",
       "dead_zone_right_rad: 0.025",
       "dead_zone_right_rad: -0.025",
       "dead_zone_right_rad",
       {"positive", "> 0", ">= 0", ">0", "non-negative", "nonnegative", "negative"}},
      {"negative_step",
       "paper-none",
       "scenarios/paper-none.yaml",
       "step_s: 0.001",
       "step_s: -0.001",
       "step_s",
       {"positive", "> 0", ">0", "negative"}},
      // unknown preset names
      {"unknown_actuator",
       "paper-none",
       "scenarios/paper-none.yaml",
       "actuator: none",
       "actuator: deadzon",
       "deadzon",
       {"deadzone", "backlash", "one of", "known", "available", "not found", "no such", "unknown"}},
      {"unknown_controller",
       "paper-none",
       "scenarios/paper-none.yaml",
       "controller: adaptive_nn",
       "controller: adaptive_mm",
       "adaptive_mm",
       {"adaptive_nn", "baseline", "one of", "known", "available", "not found", "no such", "unknown"}},
      {"unknown_aircraft",
       "paper-none",
       "scenarios/paper-none.yaml",
       "aircraft: ice101",
       "aircraft: ice102",
       "ice102",
       {"ice101", "one of", "known", "available", "not found", "no such", "unknown"}},
      {"unknown_allocator",
       "paper-none",
       "scenarios/paper-none.yaml",
       "allocator: pseudo_inverse",
       "allocator: pseudoinverse",
       "pseudoinverse",
       {"pseudo_inverse", "one of", "known", "available", "not found", "no such", "unknown"}},
      {"unknown_nonlinearity",
       "paper-deadzone",
       "actuators/deadzone.yaml",
       "nonlinearity: dead_zone",
       "nonlinearity: deadband",
       "nonlinearity",
       {"dead_zone", "backlash", "none", "one of"}},
      {"unknown_robust_term",
       "paper-none",
       "controllers/adaptive_nn.yaml",
       "robust_term: saturation",
       "robust_term: signum",
       "robust_term",
       {"sign", "saturation", "one of"}},
      {"unknown_reference_channel",
       "paper-none",
       "scenarios/paper-none.yaml",
       "{channel: beta,",
       "{channel: gamma,",
       "channel",
       {"alpha", "beta", "one of"}},
      // NaN
      {"nan_slope",
       "paper-deadzone",
       "actuators/deadzone.yaml",
       "slope: 1.12",
       "slope: .nan",
       "slope",
       {"finite", "NaN", "nan"}},
      {"nan_in_matrix",
       "paper-none",
       "aircraft/ice101.yaml",
       "[ 0.0,    -8.2125, -0.7849,  0.0,     0.1171 ]",
       "[ 0.0,    -8.2125, .nan,  0.0,     0.1171 ]",
       "M_si",
       {"finite", "NaN", "nan"}},
      {"nan_duration",
       "paper-none",
       "scenarios/paper-none.yaml",
       "duration_s: 20.0",
       "duration_s: .nan",
       "duration_s",
       {"finite", "NaN", "nan", "positive"}},
  };
  return cases;
}

class BrokenConfig : public ::testing::TestWithParam<BrokenCase> {
 protected:
  void SetUp() override {
    // A private copy of config/ that the case may break.
    for (const char* kind : {"aircraft", "actuators", "allocators", "controllers", "scenarios"}) {
      fs::copy(test::config_dir() / kind, dir_.path() / kind, fs::copy_options::recursive);
    }
  }
  test::TempDir dir_{"config"};
};

TEST_P(BrokenConfig, IsRefusedWithFileKeyAndExpectation) {
  const BrokenCase& c = GetParam();
  const fs::path file = dir_.path() / c.file;
  std::string text = read_file(file);
  const auto at = text.find(c.from);
  ASSERT_NE(at, std::string::npos) << "the shipped " << c.file << " no longer contains '" << c.from
                                   << "': update this case";
  text.replace(at, std::string(c.from).size(), c.to);
  write_file(file, text);

  const std::string scenario = (dir_.path() / "scenarios" / (std::string(c.scenario) + ".yaml")).string();
  std::string msg;
  try {
    load_scenario(scenario);
    FAIL() << c.label << ": loaded without complaint";
  } catch (const ConfigError& e) {
    msg = e.what();
  } catch (const std::exception& e) {
    FAIL() << c.label << ": threw something other than ConfigError: " << e.what();
  }
  const std::string file_name = fs::path(c.file).filename().string();
  EXPECT_NE(msg.find(file_name), std::string::npos) << "the message must name the file " << file_name << ": " << msg;
  EXPECT_NE(msg.find(c.key), std::string::npos) << "the message must name the key '" << c.key << "': " << msg;
  bool says_what = false;
  for (const char* e : c.expected) says_what = says_what || msg.find(e) != std::string::npos;
  std::string alts;
  for (const char* e : c.expected) alts += std::string(" '") + e + "'";
  EXPECT_TRUE(says_what) << "the message must say what was expected (one of" << alts << "): " << msg;
}

INSTANTIATE_TEST_SUITE_P(Cases, BrokenConfig, ::testing::ValuesIn(broken_cases()),
                         [](const ::testing::TestParamInfo<BrokenCase>& p) { return std::string(p.param.label); });

TEST(BrokenConfigFile, MissingFileIsNamed) {
  const std::string path = "/nonexistent/fcs/scenarios/nothing-here.yaml";
  try {
    load_scenario(path);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("nothing-here.yaml"), std::string::npos) << e.what();
  }
}

TEST(BrokenConfigFile, YamlSyntaxErrorIsNamed) {
  test::TempDir dir("yaml");
  const fs::path p = dir.path() / "bad.yaml";
  write_file(p, "name: [unclosed\nduration_s: 20\n");
  try {
    load_scenario(p.string());
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fcs
