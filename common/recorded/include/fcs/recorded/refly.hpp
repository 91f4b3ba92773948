// fcs-refly's work: a recorded run flown again in process, as it was or with changes, and compared
// with the recorded flight. The steps, each its own function so that they are tested on their own:
//   scenario_of     the recorded run's scenario and config tree, copied under DIR/config
//   write_reflight  that scenario with the recording's fault commands and parameter changes as its
//                   own `faults:` and `parameter_changes:` entries, and the what-if changes
//                   (--set, --controller, --allocator): DIR/config/scenarios/<name>-refly.yaml
//   refly           loads it, flies it with fly() (the nodes fcs-sim and the services run), writes
//                   DIR/trace.csv and DIR/metrics.json as fcs-sim does, the recorded flight as
//                   DIR/recorded/{trace.csv,metrics.json}, and the comparison (DIR/comparison.json,
//                   DIR/comparison.md, the overlay plots in DIR/plots through tools/fcs-plot).
#pragma once

#include "fcs/metrics.hpp"
#include "fcs/recorded/recording.hpp"
#include "fcs/trace.hpp"

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace fcs::recorded {

// A what-if the command line asks for that the run cannot take (exit 2): names the option and why.
class ReflyUsage : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The recorded run's scenario, in a config tree of its own.
struct RunSource {
  std::string scenario_file;    // DIR/run-config/scenarios/<file>
  std::string services_config;  // the run's services.yaml there
  std::string config_root;      // DIR/run-config
  std::string origin;           // where it came from, for the report
  std::string mode;             // the manifest's mode ("" without one)
  std::string note;             // a manifest overridden by --scenario ("" otherwise)
};

// The run's scenario: the recording's run manifest (fcs/recording/manifest.hpp) materialized, or
// `scenario_override` (--scenario FILE, which wins over the manifest) with the presets, services
// config and QoS of its config tree (FILE/../..), copied. Throws ReflyUsage when the recording has no
// usable manifest and no FILE is given.
RunSource scenario_of(const std::string& recording, const std::optional<std::string>& scenario_override,
                      const std::string& dir);

// The what-if changes.
struct WhatIf {
  std::vector<std::pair<std::string, std::string>> sets;  // --set KEY=VALUE, in order: in force from step 0
  std::string controller;                                 // --controller NAME ("": the run's)
  std::string allocator;                                  // --allocator NAME ("": the run's)
  bool any() const { return !sets.empty() || !controller.empty() || !allocator.empty(); }
};

// Checks one --set KEY=VALUE against the schema (key known and tunable, value of its type, unit and
// range): throws ReflyUsage naming the key and the reason.
TunableValue checked_setting(const std::string& key, const std::string& text);

// Writes the re-flight's scenario beside `source.scenario_file` and returns its path. The recorded
// changes that the what-if makes inapplicable (a key of a controller no longer flown) are left out
// with a note in `notes`. Throws ReflyUsage for a what-if the run cannot take.
std::string write_reflight(const RunSource& source, const Reconstruction& rebuilt, const WhatIf& what_if,
                           std::vector<std::string>& notes);

// Where the two flights part.
struct Parting {
  bool bitwise = false;                    // compared bit for bit (lockstep recordings); else with the tolerances
  double angle_tolerance_deg = 0.0;        // alpha, beta, u, gamma
  double rate_tolerance_deg_s = 0.0;       // p, q, r
  std::int64_t compared_steps = 0;         // steps both flights have
  std::int64_t only_recorded = 0;          // steps of the recording the re-flight has not (none: the same length)
  std::int64_t only_reflown = 0;           // steps re-flown that the recording lacks (not recorded, or incomplete)
  std::optional<std::int64_t> first_step;  // the first step where they part
  std::string first_what;                  // there: which quantity, recorded and re-flown values
};
Parting compare_traces(const std::vector<TraceRow>& recorded, const std::vector<TraceRow>& reflown, bool bitwise,
                       double angle_tolerance_deg, double rate_tolerance_deg_s);

struct ReflyOptions {
  std::string recording;
  std::string out_dir;
  std::optional<std::string> scenario;  // --scenario FILE (default: the recording's run manifest)
  WhatIf what_if;
  bool plots = true;      // draw DIR/plots with fcs-plot
  std::string plot_tool;  // fcs-plot's path ("": FCS_PLOT, else the one of this source tree)
};

struct ReflyResult {
  std::string scenario_file;  // the re-flight's
  std::string origin;         // where the run's scenario came from (RunSource::origin)
  std::string mode;           // of the recording
  RunMetrics recorded, reflown;
  Parting parting;
  std::vector<std::string> notes;
  std::string damage;  // the recording's, when damaged
  std::string plots;   // what became of the plots
};

// The whole of fcs-refly. Throws ReflyUsage (exit 2), config::ConfigError (a scenario that does not
// load: exit 2) and std::runtime_error (cannot read or write: exit 1).
ReflyResult refly(const ReflyOptions& options);

}  // namespace fcs::recorded
