// Run-time parameters (docs/PARAMETERS.md): the config keys the schema marks tunable (gains,
// adaptation rates, allocator weights and preset, FDIR thresholds and watch limits, the references),
// named by their path in the scenario's config tree ("controller.k1", "reference[0].value_deg"), and
// the changes of a run, each applied at a step boundary by the service that owns the key. The schema
// is fcs_config's: a loaded Scenario carries it (Scenario::parameters), so that the nodes check and
// apply changes through it without depending on the config layer.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace fcs {

struct Scenario;

// A parameter's value, in the unit its key's name announces.
struct TunableValue {
  enum class Type { kNumber, kInteger, kNumbers, kName };
  Type type = Type::kNumber;
  double number = 0.0;          // kNumber, kInteger
  std::vector<double> numbers;  // kNumbers
  std::string name;             // kName
  std::string unit;             // the unit it is given in ("deg"; "" for none)
  // As a scenario file writes it: "2.5", "[1, 2, 1, 1, 1]", "wls" (numbers shortest exact).
  std::string text() const;
};
// "a number", "a whole number", "a list of numbers", "a name".
const char* tunable_type_text(TunableValue::Type t);

// One tunable key of a run.
struct TunableKey {
  std::string key;    // its path in the config tree: "controller.k1", "fdir.watches[0].limit_rad"
  std::string owner;  // the service that applies it
  TunableValue::Type type = TunableValue::Type::kNumber;
  std::string unit;
  std::string range;  // the values it takes as docs/CONFIG.md states them ("> 0"; "" for any)
  std::string meaning;
};

// A change of one parameter, in force from the boundary before `step`.
struct ParameterChange {
  std::int64_t step = 0;
  std::string key;
  TunableValue value;
  std::uint64_t request_id = 0;  // the fcs/parameter_request it answers; 0: the scenario's parameter_changes
  std::string source;            // for events and logs: "parameter_changes[1]", "request 17"
};

// The tunable part of the config schema, as the nodes use it (fcs_config implements it).
class ParameterSchema {
 public:
  virtual ~ParameterSchema() = default;
  // Every tunable key of a run of `s`, in the order of the schema's tables.
  virtual std::vector<TunableKey> keys(const Scenario& s) const = 0;
  // The service that answers a request for `key` in a run of `s`: the key's owner, or the plant for
  // a key no service may tune (the model, the step, the topology) or that names nothing.
  virtual std::string owner(const Scenario& s, const std::string& key) const = 0;
  // Why `key` cannot take `v` in `s` ("" when it can): unknown, not tunable, of another type or unit,
  // out of range, not part of this run, or refused by the component it tunes. Names the key.
  virtual std::string check(const Scenario& s, const std::string& key, const TunableValue& v) const = 0;
  // Sets it in `s` as the loader reads it from a file (check first).
  virtual void apply(Scenario& s, const std::string& key, const TunableValue& v) const = 0;
  // Its value in `s`, in its key's unit.
  virtual TunableValue value(const Scenario& s, const std::string& key) const = 0;
};

}  // namespace fcs
