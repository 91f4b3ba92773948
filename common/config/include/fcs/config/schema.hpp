// The config schema: every key of every config file kind, declared once (path, type, unit, range,
// required or default, meaning) together with the field it fills. The loaders validate against it
// and read through its bindings, the campaign sets and writes dispersed keys through it, and
// docs/CONFIG.md is generated from it (fcs-config schema).
#pragma once

#include "fcs/units.hpp"

#include <cstddef>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace fcs::config::schema {

enum class FileKind {
  kServices,
  kScenario,
  kAircraft,
  kActuator,
  kAllocator,
  kController,
  kFdir,
  kBridge,
  kHosts,
  kCampaign,  // declared by fcs_campaign (campaign::campaign_schema), added with add_file_schema
};

enum class Type {
  kNumber,         // a finite number
  kInteger,        // a whole number
  kBool,           // true or false
  kString,         // a non-empty string
  kEnum,           // one of `values`
  kPreset,         // the name of a preset file config/<noun>/<name>.yaml
  kFile,           // the path of an existing regular file (`noun`), relative to this file's directory
  kVector,         // a list of `cols` numbers
  kMatrix,         // a list of `rows` rows of `cols` numbers
  kNames,          // a list of names, each one of `values`
  kSection,        // a mapping of the keys declared under it
  kNamedSections,  // a mapping with one section per name in `values` (each required), e.g. per surface
  kMapOf,          // a mapping of any names (`noun`) to the one key declared under path.<noun>
  kList,           // a list of mappings of the keys declared under path[]
  kDistribution,   // a number, or {distribution: uniform | normal | choice, ...}; of names when `values` is set
  kValue,          // a number, a list of numbers or a name: the value of the key a sibling names (parameter_changes)
};

// A numeric bound `value OP limit` (numbers; vectors: every entry).
enum class Op { kNone, kGreater, kGreaterEqual, kLess };

// Whole numbers without a declared maximum stop here.
inline constexpr long long kMaxInteger = 1000000;

// How a key reads into and writes from the C++ field it fills: built with the tables
// (common/config/src/binding.hpp), opaque here.
struct Binding;

// One key. `path` is dotted from the top of the file; `[]` stands for every entry of a list
// (faults[].at_s) and `<noun>` for every name of a kNamedSections or kMapOf key
// (surfaces.<surface>.rate_limit_deg_s).
struct Key {
  std::string path;
  Type type = Type::kNumber;
  std::string unit;  // the unit the key name's suffix announces ("s", "deg/s", ...); "" for none
  Op op = Op::kNone;
  double limit = 0.0;
  std::string bound_note;  // why the bound holds; a bound with a note is stated after the value reads as a number
  long long min_integer = 0;
  long long max_integer = kMaxInteger;
  std::vector<std::string> values;  // kEnum, kNames, kDistribution of names: the choices; kNamedSections: the names
  std::vector<int> enum_values;     // kEnum: the C++ value each of `values` stands for
  std::string noun;                 // kNamedSections, kMapOf: what a name is; kPreset: the directory; kFile: what
  std::size_t rows = 0, cols = 0;   // kMatrix: rows x cols; kVector: cols entries
  // kVector, kMatrix: what an entry is called, per dimension ({"row", "surface"}) and its names
  // (campaign dispersions name single entries: aircraft.Z_gamma_si.r.left_amt).
  std::vector<std::string> entry_nouns;
  std::vector<std::vector<std::string>> entry_names;
  std::string list_expected;    // kList, kNames, kMapOf: what it must be, as error messages say it
  std::string entry_expected;   // kList: what each entry must be
  std::size_t min_entries = 0;  // kList, kNames
  bool required = true;         // within its parent: a key of an optional section is required only there
  std::string default_value;    // used when the key (or its optional section) is absent; YAML text
  std::string when_key;         // present only when the sibling when_key has one of when_values
  std::vector<std::string> when_values;
  std::string meaning;
  // The run may change it at a step boundary (fcs-param, parameter_changes; fcs/parameters.hpp).
  bool run_time_tunable = false;
  std::shared_ptr<const Binding> binding;  // nullptr: free text, or read by a rule across keys

  Key& greater(double v) { return bound(Op::kGreater, v, ""); }
  Key& at_least(double v) { return bound(Op::kGreaterEqual, v, ""); }
  Key& bound(Op o, double v, const std::string& note) {
    op = o;
    limit = v;
    bound_note = note;
    return *this;
  }
  Key& optional(const std::string& default_yaml = "") {
    required = false;
    default_value = default_yaml;
    return *this;
  }
  // A required key of an optional section: the default applies when the section is absent.
  Key& defaults_to(const std::string& default_yaml) {
    default_value = default_yaml;
    return *this;
  }
  Key& when(const std::string& key, const std::vector<std::string>& choices) {
    when_key = key;
    when_values = choices;
    return *this;
  }
  Key& means(const std::string& text) {
    meaning = text;
    return *this;
  }
  // A gain, weight, threshold, limit or reference the run may change while it flies.
  Key& tunable() {
    run_time_tunable = true;
    return *this;
  }
  Key& entries(std::vector<std::string> nouns, std::vector<std::vector<std::string>> names) {
    entry_nouns = std::move(nouns);
    entry_names = std::move(names);
    return *this;
  }
  // The field the key fills, as written (to) or converted from degrees (to_rad); the key in degrees
  // and the field too (to_degrees). Defined with the tables (binding.hpp).
  template <class F>
  Key& to(const F& field);
  template <class F>
  Key& to_rad(const F& field);
  template <class F>
  Key& to_degrees(const F& field);
};

// A rule across keys, checked by the loader in code next to the table; listed in docs/CONFIG.md.
struct Rule {
  std::string key;  // the key an error names
  std::string text;
};

struct FileSchema {
  FileKind kind;
  std::string name;       // "services", "scenario", ...: fcs-config's KIND
  std::string location;   // "config/services.yaml", "config/scenarios/*.yaml"
  std::string about;      // one paragraph for docs/CONFIG.md
  std::vector<Key> keys;  // parents before their children, in the order error messages list known keys
  std::vector<Rule> rules;
  // Loads a file of this kind as the run does (every rule checked); throws ConfigError.
  std::function<void(const std::string& path)> load;
};

// Every file kind, in the order docs/CONFIG.md lists them: fcs_config's own, then those added.
const std::deque<FileSchema>& file_schemas();
// Throws std::logic_error for a kind not added (kCampaign before add_file_schema).
const FileSchema& file_schema(FileKind kind);
// By FileSchema::name; nullptr when unknown.
const FileSchema* file_schema(const std::string& name);
// Adds a file kind declared outside fcs_config (before any thread reads the list); a kind already
// there is kept as it is.
void add_file_schema(const FileSchema& schema);

// The declaration of a concrete key path ("faults[2].at_s", "surfaces.left_amt.rate_limit_deg_s",
// "dispersions.actuator.slope"), or nullptr when the schema does not declare it.
const Key* find_key(const FileSchema& schema, const std::string& concrete_path);
// The path of the section (or list entry) a key belongs to: "" for top-level keys.
std::string parent_path(const std::string& schema_path);
// The key's own name: the last segment of its path.
std::string leaf_name(const std::string& schema_path);

// The unit a key's name announces by its suffix (`_s` seconds, `_deg_s` deg/s, ...), the longest
// suffix winning; "" when the name ends in none of them.
using units::UnitSuffix;
inline const std::vector<UnitSuffix>& unit_suffixes() { return units::unit_suffixes(); }
inline std::string unit_of_name(const std::string& key_name) { return units::unit_of_name(key_name); }

// docs/CONFIG.md.
std::string markdown();

// Loads `path` as a file of `kind` exactly as the run does (a scenario with its presets, every
// rule across keys) and returns the validated value of each key as text: a number in its shortest
// exact form (a whole number without exponent), a list as its numbers separated by spaces (matrix
// rows by "; "), an absent optional key as its default. Throws ConfigError for a bad file, an undeclared key or one not
// set.
std::vector<std::string> values_of(FileKind kind, const std::string& path, const std::vector<std::string>& keys);
// Loads `path` as a file of `kind` as the run does; throws ConfigError.
void check_file(FileKind kind, const std::string& path);

}  // namespace fcs::config::schema
