// A Monte Carlo campaign (config/campaigns/*.yaml): a base scenario, the quantities dispersed around it
// (each with its distribution, in the unit its key names), the faults drawn per run, and the variants
// (controller / allocator presets) every dispersed run is flown with, so that they compare run by run.
#pragma once

#include "fcs/config/schema.hpp"
#include "fcs/metrics.hpp"
#include "fcs/scenario.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fcs::config::tree {
struct TreeKey;  // common/config/src/tree.hpp
}  // namespace fcs::config::tree

namespace fcs::campaign {

enum class DistributionKind { kFixed, kUniform, kNormal, kChoice };

// How a value is drawn per run. Numbers are in the unit of the key the distribution belongs to.
struct Distribution {
  DistributionKind kind = DistributionKind::kFixed;
  double min = 0.0;                // fixed: the value (min == max); uniform, normal: the bounds
  double max = 0.0;                // fixed: the value; uniform, normal: the bounds
  double mean = 0.0;               // normal
  double sigma = 0.0;              // normal
  std::vector<double> values;      // choice among numbers
  std::vector<std::string> names;  // choice among names; a fixed name is a choice of one
  std::vector<double> weights;     // choice: one per value or name, > 0
  bool of_names = false;           // draws names (surface, fault type, ...), not numbers
};

// A drawn value: a number, a name, or none (a fault field the drawn fault type does not use).
struct Value {
  enum class Kind { kNone, kNumber, kName };
  Kind kind = Kind::kNone;
  double number = 0.0;
  std::string name;
};

// One number a dispersed parameter sets: a key of the base scenario or of its aircraft or
// actuator preset, by its path from the scenario (the config tree the campaign writes per run), an
// entry of a vector or matrix key by its names: "aircraft.surfaces.left_amt.rate_limit_deg_s",
// "aircraft.Z_gamma_si.r.left_amt", "actuator.dead_zone_right_rad", "reference[2].value_deg_s".
struct Setting {
  enum class How { kValue, kNegated, kScaled };  // the drawn x, -x, or x times the base scenario's value
  std::string key;
  How how = How::kValue;
  std::shared_ptr<const config::tree::TreeKey> tree;  // the key, resolved against the schema once
};

// One dispersed quantity: a column of runs.csv.
struct Parameter {
  // The column, e.g. "actuator.dead_zone_width_rad", "aircraft.Z_gamma_scale.r.left_amt", "faults[0].at_s".
  std::string name;
  std::string key;                 // its key path in the campaign file (a wildcard key names several parameters)
  std::vector<Setting> sets;       // what it sets in the base scenario's tree (none for a drawn fault's field)
  int fault = -1;                  // a drawn fault's field: the fault's index,
  std::string fault_key;           // the key of scenario faults it fills ("at_s", "surface", ...)
  std::vector<FaultType> read_by;  // and the fault types that read it (empty: every type)
  Distribution distribution;
};

// One way of flying every run: the controller, allocator and fdir presets (and reconfiguration switch).
struct Variant {
  std::string name;        // a column prefix in runs.csv and a directory name
  std::string controller;  // preset names, as a scenario names them
  std::string allocator;
  std::string fdir;  // "": the run has no FDIR
  Reconfiguration reconfiguration = Reconfiguration::kNone;
  ControllerConfig controller_config;
  AllocatorConfig allocator_config;
  FdirConfig fdir_config;
  std::string controller_file;  // where the presets were read
  std::string allocator_file;
  std::string fdir_file;                          // "" without FDIR
  std::vector<std::string> fdir_allocator_files;  // the allocator presets the fdir preset names
};

// A run departs when it is unbounded or any of its max |errors| exceeds these.
struct DepartureLimits {
  double max_abs_alpha_deg = 0.0;
  double max_abs_beta_deg = 0.0;
  double max_abs_p_deg_s = 0.0;
};

// control: tracking and departures; fdir: also the FDIR's detections, against the drawn faults.
enum class CampaignKind { kControl, kFdir };
const char* campaign_kind_name(CampaignKind k);

// How summary.json states the uncertainty of its figures, and how often --until looks at it.
struct StatisticsSettings {
  double confidence = 0.0;      // of every interval (two-sided) and bound (one-sided), in (0, 1)
  int bootstrap_resamples = 0;  // resamples of each bootstrap interval
  int until_check_every = 0;    // --until: the target is checked after every this many runs
};

struct Campaign {
  std::string name;
  CampaignKind kind = CampaignKind::kControl;
  std::string description;
  std::string source_file;
  std::string base_scenario_name;
  Scenario base;                      // as loaded, before the campaign's duration
  std::optional<double> duration_s;   // replaces the base scenario's
  std::vector<Variant> variants;      // the first is the reference of the paired differences
  std::vector<Parameter> parameters;  // runs.csv's parameter columns, in the file's order
  int fault_count = 0;
  double envelope_period_s = 0.0;  // how often alpha, beta, p are kept for the envelope plots
  DepartureLimits departure;
  std::vector<std::string> worst_metrics;  // metric names (metric_fields()) to rank runs by
  int worst_runs_per_metric = 0;
  StatisticsSettings statistics;
  // The files the runs are built from (the written worst-run trees copy or edit them).
  std::string base_scenario_file, aircraft_file, actuator_file;
  std::string services_file;        // <config>/services.yaml if it exists (deploy/launch.sh reads it)
  std::uint64_t fingerprint = 0;    // FNV-1a of the campaign file, the files above and the variants' presets
  std::vector<std::string> inputs;  // those files, in the order hashed

  double duration() const { return duration_s ? *duration_s : base.duration_s; }
  std::int64_t steps() const;
  std::int64_t envelope_stride_steps() const;  // envelope_period_s in steps
  std::int64_t envelope_samples() const;       // samples at steps 0, stride, 2 stride, ... < steps()
};

// Whether faults of this type read the key of scenario faults (surface, type, at_s, duration_s: every
// type), as the scenario schema says.
bool fault_key_applies(const std::string& key, FaultType type);

// Loads and validates a campaign file. The base scenario is <dir of file>/../scenarios/<name>.yaml,
// variant presets <dir>/../controllers|allocators/<name>.yaml. Throws config::ConfigError naming the
// file, the key path and what was expected.
Campaign load_campaign(const std::string& path);

// The campaign file kind of the config schema (fcs-config adds it: check, get, docs/CONFIG.md).
const config::schema::FileSchema& campaign_schema();
// The parameters a campaign may disperse, as docs and messages name them
// ("aircraft.surfaces.<surface>.rate_limit_deg_s", ...).
std::vector<std::string> dispersible_parameters();

// The metrics of metrics.json, by their JSON path ("rms.alpha_deg", "total_variation_deg.left_amt", ...),
// in metrics.json's order: the metric columns of runs.csv.
enum class MetricKind { kReal, kCount, kFlag };
struct MetricField {
  std::string name;
  MetricKind kind;
};
const std::vector<MetricField>& metric_fields();
double metric_value(const RunMetrics& m, std::size_t field);  // a flag is 1 or 0
// Index of a metric by name, or -1.
int metric_index(const std::string& name);

}  // namespace fcs::campaign
