// docs/CONFIG.md, generated from the schema tables (fcs-config schema).
#include "fcs/config/schema.hpp"

#include "validate.hpp"

#include <sstream>

namespace fcs::config::schema {

namespace {

std::string code(const std::string& s) { return "`" + s + "`"; }

std::string codes(const std::vector<std::string>& items, const char* last_separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    out += (i == 0 ? "" : i + 1 == items.size() ? last_separator : ", ") + code(items[i]);
  }
  return out;
}

// A table cell: no line breaks, no column separators.
std::string cell(std::string s) {
  for (std::size_t at = s.find('|'); at != std::string::npos; at = s.find('|', at + 2)) s.replace(at, 1, "\\|");
  return s;
}

// How a campaign names one entry of a vector or matrix key: ", entries named `<row>.<surface>`".
std::string entry_text(const Key& k) {
  if (k.entry_nouns.empty()) return "";
  std::string names;
  for (const std::string& n : k.entry_nouns) names += (names.empty() ? "<" : ".<") + n + ">";
  return ", entries named " + code(names);
}

std::string type_text(const Key& k) {
  switch (k.type) {
    case Type::kNumber:
      return "number";
    case Type::kInteger:
      return "whole number";
    case Type::kBool:
      return "true or false";
    case Type::kString:
      return "string";
    case Type::kEnum:
      return "one of " + codes(k.values, ", ");
    case Type::kPreset:
      return "preset name in config/" + k.noun + "/";
    case Type::kFile:
      return "path of an existing " + k.noun + ", relative to this file";
    case Type::kNames:
      return "list of names, each one of " + codes(k.values, ", ");
    case Type::kVector:
      return "list of " + std::to_string(k.cols) + " numbers" + entry_text(k);
    case Type::kMatrix:
      return std::to_string(k.rows) + "x" + std::to_string(k.cols) + " matrix (list of rows)" + entry_text(k);
    case Type::kSection:
      return "section";
    case Type::kNamedSections:
      return "section per " + k.noun + ": " + codes(k.values, ", ");
    case Type::kMapOf:
      return "section of " + k.noun + " names";
    case Type::kList:
      return "list of sections";
    case Type::kDistribution:
      return k.values.empty() ? "distribution of numbers"
                              : "distribution of names, each one of " + codes(k.values, ", ");
    case Type::kValue:
      return "a number, a list of numbers or a name, as the key it sets takes";
  }
  return "";
}

std::string presence_text(const Key& k) {
  const std::string tunable = k.run_time_tunable ? "; **tunable at run time**" : "";
  std::string when;
  if (!k.when_key.empty()) when = "if " + code(k.when_key) + " is " + codes(k.when_values, " or ") + ": ";
  if (k.required) {
    const std::string parent = parent_path(k.path);
    const std::string absent =
        k.default_value.empty() ? "" : " (" + code(k.default_value) + " when " + code(parent) + " is absent)";
    return when + "required" + absent + tunable;
  }
  return when + "optional" + (k.default_value.empty() ? "" : ", default " + code(k.default_value)) + tunable;
}

void file_section(std::ostringstream& os, const FileSchema& s) {
  os << "\n## " << s.location << "\n\n" << s.about << " `fcs-config check " << s.name << " FILE` loads one.\n\n";
  os << "| Key | Type | Unit | Range | Present | Meaning |\n|---|---|---|---|---|---|\n";
  for (const Key& k : s.keys) {
    os << "| " << code(k.path) << " | " << cell(type_text(k)) << " | " << k.unit << " | " << cell(detail::range_text(k))
       << " | " << cell(presence_text(k)) << " | " << cell(k.meaning) << " |\n";
  }
  if (s.rules.empty()) return;
  os << "\nRules across keys (checked in code by the loader, once the table's checks pass):\n\n";
  for (const Rule& r : s.rules) os << "- " << code(r.key) << ": " << r.text << "\n";
}

void conventions(std::ostringstream& os) {
  os << "Conventions, for every file:\n\n"
        "- A key's unit is the suffix of its name:";
  const auto& units = unit_suffixes();
  for (std::size_t i = 0; i < units.size(); ++i) {
    os << (i == 0 ? " " : ", ") << code(units[i].suffix) << " " << units[i].what;
  }
  os << ". A key without one has no unit of its own (its meaning says when it has one).\n"
        "- Numbers must be finite; whole numbers are at most "
     << kMaxInteger
     << " unless their range says otherwise.\n"
        "- A key the schema does not declare is an error, so that a typo is not silently ignored; so is a key "
        "written twice.\n"
        "- `a.b` is key `b` of section `a`; `x[]` is each entry of list `x`; `<surface>` is each surface by name "
        "(`<parameter>` each name a campaign gives).\n"
        "- A required key of an optional section is required when the section is there; its default applies "
        "when the section is absent.\n"
        "- A distribution (campaign files) is a number (fixed) or `{distribution: uniform, min, max}`, "
        "`{distribution: normal, mean, sigma, min, max}` or `{distribution: choice, values: [...], weights: [...]}` "
        "(weights optional, each > 0); one of names is a name or a choice among names. Its numbers are in the "
        "unit of the key it draws.\n"
        "- A key **tunable at run time** may change while the run flies, at a step boundary: `fcs-param set`, "
        "a scenario's `parameter_changes` (docs/PARAMETERS.md). Its name there is "
        "its path from the scenario: the scenario's own keys as in its file, a preset's after the scenario key "
        "naming the preset (`controller.k1`, `fdir.watches[0].limit_deg`).\n";
}

}  // namespace

std::string markdown() {
  std::ostringstream os;
  os << "# Configuration reference\n\n"
        "<!-- Generated by `fcs-config schema` from common/config/src/tables.cpp and "
        "common/campaign/src/campaign_schema.cpp: do not edit. ctest config.docs_current fails when this file and "
        "the schema differ; regenerate with `cmake --build build --target config-doc`. -->\n\n"
        "Every key of every config file kind (`config/services.yaml`, the scenarios and their presets, "
        "`config/bridge.yaml`, the host inventories and the campaigns), declared once in a table together with "
        "the field of the code it fills. The loaders (fcs-sim, every service and tool, `fcs-config`) validate each "
        "file against its table and read it through it; an error names the file, the key and what was expected. "
        "`fcs-config get KIND FILE KEY...` prints validated values (deploy/launch.sh reads `launch.*` that way).\n\n";
  conventions(os);
  for (const FileSchema& s : file_schemas()) file_section(os, s);
  return os.str();
}

}  // namespace fcs::config::schema
