// The config schema (fcs/config/schema.hpp) against itself, the key names and the shipped config/
// files: units agree with the names' suffixes, the table is well formed, every key of a shipped file
// is declared and every required key is there, every key but free text fills a field, defaults
// agree with the structs' own, and values_of answers what the launcher asks.
#include "fcs/config/loader.hpp"
#include "fcs/config/schema.hpp"
#include "fcs/config/services.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fcs {
namespace {

namespace fs = std::filesystem;
namespace schema = config::schema;
using schema::FileSchema;
using schema::Key;
using schema::Type;

TEST(ConfigSchema, UnitSuffixesAreRead) {
  EXPECT_EQ(schema::unit_of_name("duration_s"), "s");
  EXPECT_EQ(schema::unit_of_name("p_deg_s"), "deg/s");
  EXPECT_EQ(schema::unit_of_name("rate_abs_max_rad_s"), "rad/s");
  EXPECT_EQ(schema::unit_of_name("angular_acceleration_abs_max_rad_s2"), "rad/s^2");
  EXPECT_EQ(schema::unit_of_name("frequency_hz"), "Hz");
  EXPECT_EQ(schema::unit_of_name("status_period_ms"), "ms");
  EXPECT_EQ(schema::unit_of_name("k1"), "");
  EXPECT_EQ(schema::unit_of_name("weights"), "");
  EXPECT_EQ(schema::unit_of_name("_s"), "");  // a suffix alone is not a name with a unit
}

// The declared unit is the one the key's name announces, and a name without a unit suffix declares none.
TEST(ConfigSchema, DeclaredUnitsAreTheNamesSuffixes) {
  for (const FileSchema& s : schema::file_schemas()) {
    for (const Key& k : s.keys) {
      EXPECT_EQ(k.unit, schema::unit_of_name(schema::leaf_name(k.path))) << s.name << ": " << k.path;
    }
  }
}

// Parents before children, paths unique, every `when` names an enum sibling and some of its values.
TEST(ConfigSchema, TablesAreWellFormed) {
  for (const FileSchema& s : schema::file_schemas()) {
    std::map<std::string, const Key*> seen;
    for (const Key& k : s.keys) {
      EXPECT_EQ(seen.count(k.path), 0u) << s.name << ": " << k.path << " declared twice";
      const std::string parent = schema::parent_path(k.path);
      if (!parent.empty()) {
        const bool by_name = parent.back() == '>';
        const std::string owner = by_name ? schema::parent_path(parent) : parent.substr(0, parent.find("[]"));
        ASSERT_EQ(seen.count(owner), 1u) << s.name << ": " << k.path << " comes before its parent " << owner;
        const Type t = seen[owner]->type;
        EXPECT_TRUE(t == Type::kSection || t == Type::kNamedSections || t == Type::kMapOf || t == Type::kList)
            << k.path;
      }
      EXPECT_FALSE(k.meaning.empty()) << s.name << ": " << k.path << " has no meaning";
      if (!k.when_key.empty()) {
        const std::string sibling = parent.empty() ? k.when_key : parent + "." + k.when_key;
        ASSERT_EQ(seen.count(sibling), 1u) << k.path << ": `when` names " << sibling << ", not declared before it";
        EXPECT_EQ(seen[sibling]->type, Type::kEnum) << sibling;
        for (const auto& v : k.when_values) {
          const auto& choices = seen[sibling]->values;
          EXPECT_NE(std::find(choices.begin(), choices.end(), v), choices.end()) << k.path << ": " << v;
        }
      }
      seen[k.path] = &k;
    }
  }
}

// Every key fills the field it declares, but sections (their keys do), free text, and the few a
// rule across keys reads (listed in the schema's rules).
TEST(ConfigSchema, EveryKeyButFreeTextAndRuleKeysFillsAField) {
  const std::vector<std::string> unbound = {
      "scenario:description", "aircraft:name",         "aircraft:description",
      "actuator:description", "allocator:description", "controller:description",
      "fdir:description",     "fdir:watches[].action", "scenario:parameter_changes[].value"};
  for (const FileSchema& s : schema::file_schemas()) {
    for (const Key& k : s.keys) {
      const bool container = k.type == Type::kSection || k.type == Type::kNamedSections;
      const bool listed = std::find(unbound.begin(), unbound.end(), s.name + ":" + k.path) != unbound.end();
      EXPECT_EQ(k.binding == nullptr, container || listed) << s.name << ": " << k.path;
    }
  }
}

TEST(ConfigSchema, FindKeyMapsConcretePaths) {
  const FileSchema& scenario = schema::file_schema(schema::FileKind::kScenario);
  const FileSchema& aircraft = schema::file_schema(schema::FileKind::kAircraft);
  ASSERT_NE(schema::find_key(scenario, "faults[2].at_s"), nullptr);
  EXPECT_EQ(schema::find_key(scenario, "faults[2].at_s")->path, "faults[].at_s");
  EXPECT_EQ(schema::find_key(scenario, "initial_state.p_deg_s")->path, "initial_state.p_deg_s");
  EXPECT_EQ(schema::find_key(aircraft, "surfaces.left_amt.rate_limit_deg_s")->path,
            "surfaces.<surface>.rate_limit_deg_s");
  EXPECT_EQ(schema::find_key(aircraft, "surfaces.rudder.rate_limit_deg_s"), nullptr);
  EXPECT_EQ(schema::find_key(scenario, "faults.at_s"), nullptr);
  EXPECT_EQ(schema::find_key(scenario, "faults[x].at_s"), nullptr);
  EXPECT_EQ(schema::find_key(scenario, "duration_s[0]"), nullptr);
  EXPECT_EQ(schema::find_key(scenario, "nothing"), nullptr);
}

// ---------------------------------------------------------------- the shipped files

struct Walk {
  const FileSchema& schema;
  std::string file;
  std::vector<std::string> problems;
  int keys_seen = 0;

  // Every key of the mapping declared; every required key of `spath` that applies present.
  void mapping(const YAML::Node& map, const std::string& concrete, const std::string& spath) {
    for (const auto& kv : map) {
      const std::string path = (concrete.empty() ? "" : concrete + ".") + kv.first.as<std::string>();
      const Key* k = schema::find_key(schema, path);
      ++keys_seen;
      if (k == nullptr) {
        problems.push_back(file + ": '" + path + "' is not declared");
      } else {
        nested(*k, kv.second, path);
      }
    }
    for (const Key& k : schema.keys) {
      if (schema::parent_path(k.path) != spath || !k.required || !applies(k, map)) continue;
      const std::string name = schema::leaf_name(k.path);
      if (!map[name].IsDefined()) problems.push_back(file + ": required '" + k.path + "' missing in " + concrete);
    }
  }
  void nested(const Key& k, const YAML::Node& n, const std::string& path) {
    if (k.type == Type::kSection) mapping(n, path, k.path);
    if (k.type == Type::kNamedSections) {
      const std::string each = k.path + ".<" + k.noun + ">";
      for (const auto& kv : n) mapping(kv.second, path + "." + kv.first.as<std::string>(), each);
    }
    if (k.type == Type::kList) {
      for (std::size_t i = 0; i < n.size(); ++i) mapping(n[i], path + "[" + std::to_string(i) + "]", k.path + "[]");
    }
  }
  static bool applies(const Key& k, const YAML::Node& map) {
    if (k.when_key.empty()) return true;
    const YAML::Node d = map[k.when_key];
    return d.IsScalar() && std::find(k.when_values.begin(), k.when_values.end(), d.Scalar()) != k.when_values.end();
  }
};

// The shipped files of one kind, from the schema's own location ("config/scenarios/*.yaml").
std::vector<fs::path> shipped_files(const FileSchema& s) {
  const fs::path where = test::source_dir() / s.location;
  if (where.filename() != "*.yaml") return {where};
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(where.parent_path())) {
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  }
  return out;
}

TEST(ConfigSchema, ShippedFilesUseDeclaredKeysAndHaveEveryRequiredOne) {
  int files = 0;
  for (const FileSchema& s : schema::file_schemas()) {
    const std::vector<fs::path> paths = shipped_files(s);
    EXPECT_FALSE(paths.empty()) << s.location << ": no shipped file";
    for (const fs::path& p : paths) {
      Walk w{s, p.string(), {}, 0};
      w.mapping(YAML::LoadFile(p.string()), "", "");
      EXPECT_GT(w.keys_seen, 2) << p;
      for (const auto& problem : w.problems) ADD_FAILURE() << problem;
      ++files;
    }
  }
  EXPECT_GE(files, 30);  // 19 scenarios, 11 presets, services.yaml
}

// The walk itself finds an undeclared key and a missing required one.
TEST(ConfigSchema, TheWalkFindsAnUndeclaredAndAMissingKey) {
  const FileSchema& s = schema::file_schema(schema::FileKind::kActuator);
  Walk w{s, "inline", {}, 0};
  w.mapping(YAML::Load("{nonlinearity: dead_zone, slope: 1, lag_time_constant_s: 0, dead_zone_right_rad: 0.1, "
                       "dead_zone_width: 2}"),
            "", "");
  ASSERT_EQ(w.problems.size(), 2u);
  EXPECT_EQ(w.problems[0], "inline: 'dead_zone_width' is not declared");
  EXPECT_EQ(w.problems[1], "inline: required 'dead_zone_left_rad' missing in ");
}

// ---------------------------------------------------------------- defaults and values_of

std::string copy_of_config(const test::TempDir& dir) {
  fs::copy(test::config_dir(), dir.path() / "config", fs::copy_options::recursive);
  return (dir.path() / "config").string();
}

void replace_in(const fs::path& file, const std::string& from, const std::string& to) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << file << " has no '" << from << "'";
  text.replace(at, from.size(), to);
  std::ofstream(file, std::ios::trunc) << text;
}

TEST(ConfigSchema, FaultDefaultsAreTheStructsDefaults) {
  test::TempDir dir("schema_fault");
  const fs::path scenario = fs::path(copy_of_config(dir)) / "scenarios" / "fault-stuck-left-elevon.yaml";
  replace_in(scenario, "type: stuck,", "type: hardover,");
  const Scenario s = config::load_scenario(scenario.string());
  ASSERT_EQ(s.faults.size(), 1u);
  const FaultSpec defaults;
  EXPECT_EQ(s.faults[0].spec.duration_s, defaults.duration_s);
  EXPECT_EQ(s.faults[0].spec.hardover, defaults.hardover);
  const auto v = schema::values_of(schema::FileKind::kScenario, scenario.string(),
                                   {"faults[0].direction", "faults[0].duration_s", "faults[0].type"});
  EXPECT_EQ(v, (std::vector<std::string>{"latched", "0", "hardover"}));
}

TEST(ConfigSchema, ValuesOfPrintsValidatedValues) {
  const std::string services = (test::config_dir() / "services.yaml").string();
  EXPECT_EQ(schema::values_of(schema::FileKind::kServices, services,
                              {"launch.exit_timeout_s", "launch.stop_timeout_s", "default_domain_id",
                               "sample_limits.angle_abs_max_rad", "qos_profiles_file"}),
            (std::vector<std::string>{"15", "5", "0", "3.141592653589793", "qos/fcs_profiles.xml"}));
  const std::string wls = (test::config_dir() / "allocators" / "wls_fault_tolerant.yaml").string();
  EXPECT_EQ(schema::values_of(schema::FileKind::kAllocator, wls, {"wls.W_v", "wls.gamma", "type"}),
            (std::vector<std::string>{"1 1 5.5", "1000000", "wls"}));
  const std::string aircraft = (test::config_dir() / "aircraft" / "ice101.yaml").string();
  const std::string m = schema::values_of(schema::FileKind::kAircraft, aircraft, {"M_si"})[0];
  EXPECT_EQ(m.substr(0, m.find(';')), "-0.6344 0.0027 0 0.9871 0");
  EXPECT_EQ(std::count(m.begin(), m.end(), ';'), 4);
}

std::string error_of(schema::FileKind kind, const std::string& path, const std::string& key) {
  try {
    schema::values_of(kind, path, {key});
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ConfigSchema, ValuesOfRefusesWhatIsNotAValue) {
  const std::string services = (test::config_dir() / "services.yaml").string();
  const auto kS = schema::FileKind::kServices;
  EXPECT_EQ(error_of(kS, services, "launch.stop_timeout"),
            services + ": key 'launch.stop_timeout' is not a key of services files (docs/CONFIG.md lists them)");
  EXPECT_EQ(error_of(kS, services, "launch"), services + ": key 'launch' is a section: ask for one of its keys");
  const std::string none = test::scenario_path("paper-none");
  EXPECT_EQ(error_of(schema::FileKind::kScenario, none, "faults[0].at_s"),
            none +
                ": key 'faults[0].at_s' is not set (optional without a default, or left out by this file's "
                "choices)");
  EXPECT_EQ(error_of(schema::FileKind::kScenario, none, "reference"),
            none + ": key 'reference' is a list of 3 entries: ask for reference[<i>].<key>");
  // A broken file is refused with the loader's message, whatever the key.
  EXPECT_EQ(error_of(kS, "/nonexistent/services.yaml", "launch.stop_timeout_s"),
            "/nonexistent/services.yaml: cannot open file");
}

TEST(ConfigSchema, MarkdownListsEveryKey) {
  const std::string md = schema::markdown();
  for (const FileSchema& s : schema::file_schemas()) {
    EXPECT_NE(md.find("\n## " + s.location + "\n"), std::string::npos) << s.location;
    for (const Key& k : s.keys) EXPECT_NE(md.find("| `" + k.path + "` |"), std::string::npos) << k.path;
  }
}

}  // namespace
}  // namespace fcs
