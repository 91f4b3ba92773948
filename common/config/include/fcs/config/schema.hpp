// The config schema: every key of config/services.yaml, the scenarios and the presets, declared once
// (path, type, unit, range, required or default, meaning). The loaders validate against it and
// docs/CONFIG.md is generated from it (fcs-config schema).
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace fcs::config::schema {

enum class FileKind { kServices, kScenario, kAircraft, kActuator, kAllocator, kController, kFdir };

enum class Type {
  kNumber,         // a finite number
  kInteger,        // a whole number
  kBool,           // true or false
  kString,         // a non-empty string
  kEnum,           // one of `values`
  kPreset,         // the name of a preset file config/<noun>/<name>.yaml
  kVector,         // a list of `cols` numbers
  kMatrix,         // a list of `rows` rows of `cols` numbers
  kSection,        // a mapping of the keys declared under it
  kNamedSections,  // a mapping with one section per name in `values` (each required), e.g. per surface
  kList,           // a list of mappings of the keys declared under path[]
};

// A numeric bound `value OP limit` (numbers; vectors: every entry).
enum class Op { kNone, kGreater, kGreaterEqual, kLess };

// Whole numbers without a declared maximum stop here.
inline constexpr long long kMaxInteger = 1000000;

// One key. `path` is dotted from the top of the file; `[]` stands for every entry of a list
// (faults[].at_s) and `<noun>` for every name of a kNamedSections key (surfaces.<surface>.rate_limit_deg_s).
struct Key {
  std::string path;
  Type type = Type::kNumber;
  std::string unit;  // the unit the key name's suffix announces ("s", "deg/s", ...); "" for none
  Op op = Op::kNone;
  double limit = 0.0;
  std::string bound_note;  // why the bound holds; a bound with a note is stated after the value reads as a number
  long long min_integer = 0;
  long long max_integer = kMaxInteger;
  std::vector<std::string> values;  // kEnum: the choices; kNamedSections: the names
  std::string noun;                 // kNamedSections: what a name is ("surface"); kPreset: the preset directory
  std::size_t rows = 0, cols = 0;   // kMatrix: rows x cols; kVector: cols entries
  std::string list_expected;        // kList: what the list must be, as error messages say it
  std::string entry_expected;       // kList: what each entry must be
  bool required = true;             // within its parent: a key of an optional section is required only there
  std::string default_value;        // used when the key (or its optional section) is absent; YAML text
  std::string when_key;             // present only when the sibling when_key has one of when_values
  std::vector<std::string> when_values;
  std::string meaning;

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
};

// Every file kind, in the order docs/CONFIG.md lists them.
const std::vector<FileSchema>& file_schemas();
const FileSchema& file_schema(FileKind kind);
// By FileSchema::name; nullptr when unknown.
const FileSchema* file_schema(const std::string& name);

// The declaration of a concrete key path ("faults[2].at_s", "surfaces.left_amt.rate_limit_deg_s"),
// or nullptr when the schema does not declare it.
const Key* find_key(const FileSchema& schema, const std::string& concrete_path);
// The path of the section (or list entry) a key belongs to: "" for top-level keys.
std::string parent_path(const std::string& schema_path);
// The key's own name: the last segment of its path.
std::string leaf_name(const std::string& schema_path);

// The unit a key's name announces by its suffix (`_s` seconds, `_deg_s` deg/s, ...), the longest
// suffix winning; "" when the name ends in none of them.
struct UnitSuffix {
  std::string suffix;  // "_deg_s"
  std::string unit;    // "deg/s"
  std::string what;    // "degrees per second"
};
const std::vector<UnitSuffix>& unit_suffixes();
std::string unit_of_name(const std::string& key_name);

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
