// A scenario's config tree: the scenario file and the presets it names. A key of the tree is
// named by its path from the scenario: the scenario's own keys as in its file
// ("reference[2].value_deg_s"), a preset's after the scenario key that names the preset
// ("aircraft.surfaces.left_amt.rate_limit_deg_s"), and one entry of a vector or matrix key by the
// names of its entries ("aircraft.Z_gamma_si.r.left_amt"). Setting a number through the tree is
// what the loader does with that number written there; writing it puts it where the loader reads
// it. Internal to fcs_config (fcs_campaign's dispersions and written trees use it).
#pragma once

#include "fcs/scenario.hpp"
#include "table.hpp"

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

namespace fcs::config::tree {

struct TreeKey {
  std::string path;                          // as named from the scenario
  std::string preset;                        // "" (the scenario's own key) or the preset key ("aircraft")
  const schema::FileSchema* file = nullptr;  // the schema of the file the key is in
  std::string file_path;                     // its concrete path in that file
  detail::Resolved key;                      // its declaration and indices there
  detail::Resolved preset_key;               // the scenario's key naming the preset, when there is one
  std::vector<std::size_t> entry;            // a vector or matrix key's entry ({i}, {row, col})
};

// A dotted path's segments ("reference[2].value_deg" -> "reference[2]", "value_deg"), and back.
std::vector<std::string> segments(const std::string& path);
std::string joined(const std::vector<std::string>& segments);

// nullopt when the path names no key of the tree.
std::optional<TreeKey> find(const std::string& path);

// A number of a number, vector or matrix key, in the key's unit (a key in degrees: degrees).
void set_number(Scenario& s, const TreeKey& k, double x);
// The number back, in the key's unit (exact for a key without conversion).
double number(const Scenario& s, const TreeKey& k);
// The key's value as its file would write it (names, choices; numbers shortest exact).
YAML::Node written(const Scenario& s, const TreeKey& k);
// A list key: its entries.
std::size_t entries(const Scenario& s, const TreeKey& k);
// Sets the key's scalar in the YAML document of its file.
void write(YAML::Node doc, const TreeKey& k, const std::string& text);

// A new last entry of the scenario's list key `list` ("faults"), its keys set from `given` (key ->
// the text its file would hold: a name, or a number as std::to_chars writes it) and the absent ones
// from the table's defaults where their `when` holds: what the loader reads from that entry
// written out. A key the entry cannot have, or a required one missing, is a caller's bug
// (std::logic_error).
void append_entry(Scenario& s, const std::string& list, const std::vector<std::pair<std::string, std::string>>& given);

}  // namespace fcs::config::tree
