# One surface fault per run -- which surface, which kind, when and how bad all drawn -- on the dead-zone
# aircraft dispersed, flown with config/fdir/default.yaml: how soon the FDIR detects each kind of fault
# on each surface, how often it misses one, and what it diagnoses it as (the confusion matrix).
# docs/CAMPAIGNS.md runs it 1000 times. Every distribution is in the unit its parameter's name ends with.
name: fdir-faults
kind: fdir
description: a random surface fault per run on paper-deadzone dispersed, adaptive_nn with config/fdir/default.yaml
base_scenario: paper-deadzone
duration_s: 10.0
variants:
  - {name: adaptive_nn, controller: adaptive_nn, fdir: default}
dispersions:
  aircraft.Z_gamma_scale.r: {distribution: uniform, min: 0.5, max: 1.5}     # SPEC A1's yaw row
  aircraft.uncertainty_f_delta.gain: {distribution: uniform, min: -0.24, max: 0.0}
  aircraft.disturbance_d.gain_rad: {distribution: uniform, min: 0.0, max: 0.024}
  actuator.dead_zone_right_rad: {distribution: uniform, min: 0.0125, max: 0.05}
  actuator.dead_zone_left_rad: {distribution: uniform, min: 0.0125, max: 0.05}
  initial_state.alpha_deg: {distribution: normal, mean: 0.0, sigma: 1.0, min: -3.0, max: 3.0}
  reference[0].value_deg: {distribution: uniform, min: 2.0, max: 8.0}
  reference[2].value_deg_s: {distribution: uniform, min: 5.0, max: 20.0}
faults:
  - surface: {distribution: choice, values: [left_elevon, right_elevon, pitch_flap, left_amt, right_amt]}
    type: {distribution: choice, values: [stuck, hardover, float, loss_of_effectiveness, bias, rate_degradation, oscillation]}
    at_s: {distribution: uniform, min: 1.0, max: 8.0}    # before, during and after the reference steps
    angle_deg: {distribution: uniform, min: 0.0, max: 30.0}     # stuck: within every surface's travel
    direction: {distribution: choice, values: [upper, lower]}   # hardover
    factor: {distribution: uniform, min: 0.05, max: 0.8}        # loss_of_effectiveness, rate_degradation: what is left
    bias_deg: {distribution: uniform, min: 0.5, max: 3.0}
    amplitude_deg: {distribution: uniform, min: 0.5, max: 3.0}  # oscillation
    frequency_hz: {distribution: uniform, min: 1.0, max: 5.0}
    mode: {distribution: choice, values: [liquid, solid]}
envelope_period_s: 0.1
departure:
  max_abs_alpha_deg: 15.0
  max_abs_beta_deg: 10.0
  max_abs_p_deg_s: 60.0
worst:
  metrics: [rms.alpha_deg, rms.beta_deg]
  runs_per_metric: 1
