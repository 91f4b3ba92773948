# FDIR over dispersed runs, for the tests: one drawn fault per run (2 s runs), and no fault in the
# nominal copy the test makes (faults: []).
name: ci-fdir
kind: fdir
description: a drawn surface fault per run on paper-none, detected by config/fdir/default.yaml, 2 s runs
base_scenario: paper-none
duration_s: 2.0
variants:
  - {name: adaptive_nn, controller: adaptive_nn, fdir: default}
  - {name: baseline, controller: baseline, fdir: default}
dispersions:
  initial_state.alpha_deg: {distribution: uniform, min: -2.0, max: 2.0}
  reference[0].value_deg: {distribution: uniform, min: 2.0, max: 8.0}
  aircraft.disturbance_d.gain_rad: {distribution: uniform, min: 0.0, max: 0.01}
faults:
  - surface: {distribution: choice, values: [left_elevon, right_elevon, pitch_flap, left_amt, right_amt]}
    type: {distribution: choice, values: [stuck, hardover, float, loss_of_effectiveness, bias]}
    at_s: {distribution: uniform, min: 0.5, max: 1.2}
    angle_deg: {distribution: uniform, min: 2.0, max: 20.0}
    direction: {distribution: choice, values: [upper, lower]}
    factor: {distribution: uniform, min: 0.2, max: 0.6}
    bias_deg: {distribution: uniform, min: 1.0, max: 3.0}
envelope_period_s: 0.1
departure: {max_abs_alpha_deg: 15.0, max_abs_beta_deg: 10.0, max_abs_p_deg_s: 60.0}
worst: {metrics: [rms.alpha_deg], runs_per_metric: 1}
