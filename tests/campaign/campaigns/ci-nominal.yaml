# Zero dispersion: every run is the base scenario, flown with the controllers of paper-deadzone and
# paper-deadzone-baseline; its rows must equal fcs-sim's metrics.json of those two scenarios.
name: ci-nominal
description: paper-deadzone without dispersions, adaptive_nn and baseline
base_scenario: paper-deadzone
variants:
  - {name: adaptive_nn, controller: adaptive_nn}
  - {name: baseline, controller: baseline}
dispersions: {}
departure: {max_abs_alpha_deg: 15.0, max_abs_beta_deg: 10.0, max_abs_p_deg_s: 60.0}
worst: {metrics: [rms.alpha_deg], runs_per_metric: 1}
