#include "fcs/campaign/scenario_tree.hpp"

#include "drawn.hpp"
#include "tree.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

namespace fcs::campaign {

namespace {

namespace fs = std::filesystem;

void write_yaml(const fs::path& file, const YAML::Node& node, const std::string& header) {
  YAML::Emitter out;
  out << node;
  if (!out.good()) throw std::runtime_error("cannot write " + file.string() + ": " + out.GetLastError());
  std::ofstream f(file, std::ios::binary | std::ios::trunc);
  f << header << out.c_str() << "\n";
  if (!f.flush()) throw std::runtime_error("write to " + file.string() + " failed");
}

void copy_verbatim(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  if (ec) throw std::runtime_error("cannot copy " + from.string() + " to " + to.string() + ": " + ec.message());
}

void create_tree_dirs(const fs::path& root) {
  for (const char* kind : {"scenarios", "aircraft", "actuators", "controllers", "allocators"}) {
    std::error_code ec;
    fs::create_directories(root / kind, ec);
    if (ec) throw std::runtime_error("cannot create " + (root / kind).string() + ": " + ec.message());
  }
}

// The base files a run rewrites, as loaded, by the scenario key that names each ("" the scenario
// itself), and whether the run changed each.
struct TreeDocs {
  std::map<std::string, YAML::Node> docs;
  std::set<std::string> changed;

  // A number where the loader reads it: its key's place in the file of the tree the key is in.
  void set(const config::tree::TreeKey& k, double value) {
    const auto doc = docs.find(k.preset);
    if (doc == docs.end()) throw std::logic_error("a campaign sets " + k.path + ", in a file it does not write");
    config::tree::write(doc->second, k, format_number(value));
    changed.insert(k.preset);
  }
};

std::string text_of(const Scenario& s, const std::string& key) {
  return config::tree::written(s, *config::tree::find(key)).Scalar();
}

// The name, description, presets and duration of the run in its scenario file.
void write_scenario_header(const Campaign& c, const Scenario& s, const std::string& what, YAML::Node& scenario) {
  scenario["name"] = text_of(s, "name");
  scenario["description"] = what + ", written by fcs-campaign";
  for (const char* key : {"controller", "allocator", "reconfiguration"}) scenario[key] = text_of(s, key);
  if (!s.fdir.name.empty()) scenario["fdir"] = s.fdir.name;
  if (c.duration_s) scenario["duration_s"] = format_number(config::tree::number(s, *config::tree::find("duration_s")));
}

// The drawn faults after the base scenario's.
void append_faults(const Campaign& c, const Sample& sample, YAML::Node& scenario) {
  YAML::Node fault_list = scenario["faults"];
  for (std::size_t k = 0; k < static_cast<std::size_t>(c.fault_count); ++k) {
    YAML::Node f(YAML::NodeType::Map);
    for (const auto& [key, text] : detail::drawn_fault(c, sample, k)) f[key] = text;
    fault_list.push_back(f);
  }
  if (c.fault_count > 0) fault_list.SetStyle(YAML::EmitterStyle::Block);
}

// The preset's own description no longer describes the dispersed values.
void redescribe(YAML::Node& preset, const std::string& what) {
  const std::string old = preset["description"].IsScalar() ? preset["description"].Scalar() + "; " : "";
  preset["description"] = old + "values dispersed for " + what;
}

// A preset the run changed is written out; one it did not is copied byte for byte.
void write_preset(bool changed, const YAML::Node& preset, const std::string& header, const std::string& source,
                  const fs::path& to) {
  if (changed) {
    write_yaml(to, preset, header);
  } else {
    copy_verbatim(source, to);
  }
}

// deploy/launch.sh reads <scenario dir>/../services.yaml and the QoS file it names (when that is
// inside the services file's directory).
void copy_services(const std::string& services_file, const fs::path& root) {
  copy_verbatim(services_file, root / "services.yaml");
  const YAML::Node services = YAML::LoadFile(services_file);
  const YAML::Node qos = services["qos_profiles_file"];
  if (!qos.IsScalar()) return;
  const fs::path rel(qos.Scalar());
  const fs::path from = fs::path(services_file).parent_path() / rel;
  if (rel.is_relative() && rel.lexically_normal().string().rfind("..", 0) != 0 && fs::exists(from)) {
    std::error_code ec;
    fs::create_directories((root / rel).parent_path(), ec);
    copy_verbatim(from, root / rel);
  }
}

}  // namespace

std::string write_scenario_tree(const Campaign& c, const Sample& sample, std::size_t variant, const std::string& dir) {
  const Scenario s = scenario_for(c, sample, variant);  // the values as flown
  const Variant& v = c.variants.at(variant);
  const fs::path root(dir);
  create_tree_dirs(root);

  TreeDocs d;
  d.docs[""] = YAML::LoadFile(c.base_scenario_file);
  d.docs["aircraft"] = YAML::LoadFile(c.aircraft_file);
  d.docs["actuator"] = YAML::LoadFile(c.actuator_file);
  YAML::Node& scenario = d.docs[""];
  const std::string aircraft_name = scenario["aircraft"].Scalar();
  const std::string actuator_name = scenario["actuator"].Scalar();

  const std::string what = "run " + std::to_string(sample.run) + " of campaign " + c.name + " (seed " +
                           std::to_string(sample.seed) + "), variant " + v.name;
  write_scenario_header(c, s, what, scenario);
  for (std::size_t i = 0; i < c.parameters.size(); ++i) {
    for (const Setting& set : c.parameters[i].sets) {
      d.set(*set.tree, detail::setting_value(c, set, sample.values[i].number));
    }
  }
  append_faults(c, sample, scenario);
  redescribe(d.docs["aircraft"], what);
  redescribe(d.docs["actuator"], what);

  const std::string header = "# " + what + ". Written by fcs-campaign; re-fly: fcs-sim --scenario <this file>\n";
  const fs::path scenario_file = root / "scenarios" / (s.name + ".yaml");
  write_yaml(scenario_file, scenario, header);
  write_preset(d.changed.count("aircraft") != 0, d.docs["aircraft"], "# The aircraft of " + what + ".\n",
               c.aircraft_file, root / "aircraft" / (aircraft_name + ".yaml"));
  write_preset(d.changed.count("actuator") != 0, d.docs["actuator"], "# The actuators of " + what + ".\n",
               c.actuator_file, root / "actuators" / (actuator_name + ".yaml"));
  copy_verbatim(v.controller_file, root / "controllers" / (v.controller + ".yaml"));
  copy_verbatim(v.allocator_file, root / "allocators" / (v.allocator + ".yaml"));
  if (!v.fdir.empty()) {
    std::error_code ec;
    fs::create_directories(root / "fdir", ec);
    if (ec) throw std::runtime_error("cannot create " + (root / "fdir").string() + ": " + ec.message());
    copy_verbatim(v.fdir_file, root / "fdir" / (v.fdir + ".yaml"));
    for (const std::string& f : v.fdir_allocator_files) copy_verbatim(f, root / "allocators" / fs::path(f).filename());
  }
  if (!c.services_file.empty()) copy_services(c.services_file, root);
  return scenario_file.string();
}

}  // namespace fcs::campaign
