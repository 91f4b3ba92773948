# A short campaign touching every kind of dispersion and every fault field, for the tests: 2 s runs.
name: ci-deadzone
description: every dispersion kind on paper-deadzone, 2 s runs
base_scenario: paper-deadzone
duration_s: 2.0
variants:
  - {name: adaptive_nn, controller: adaptive_nn}
  - {name: baseline, controller: baseline}
dispersions:
  aircraft.Z_gamma_si.r.left_elevon: {distribution: uniform, min: -0.4, max: -0.2}
  aircraft.Z_gamma_scale.p.*: {distribution: normal, mean: 1.0, sigma: 0.1, min: 0.8, max: 1.2}
  aircraft.Z_gamma_scale.q: {distribution: choice, values: [0.9, 1.0, 1.1], weights: [1, 2, 1]}
  aircraft.uncertainty_f_delta.gain: {distribution: uniform, min: -0.24, max: 0.0}
  aircraft.uncertainty_f_delta.yaw_factor: {distribution: uniform, min: 0.0, max: 0.02}
  aircraft.disturbance_d.gain_rad: {distribution: uniform, min: 0.0, max: 0.024}
  aircraft.disturbance_d.weights.pitch_flap: {distribution: uniform, min: 0.0, max: 0.5}
  aircraft.surfaces.*.rate_limit_deg_s: {distribution: uniform, min: 40, max: 150}
  aircraft.surfaces.left_elevon.position_min_deg: {distribution: uniform, min: -30, max: -25}
  aircraft.surfaces.right_amt.position_max_deg: {distribution: uniform, min: 45, max: 60}
  actuator.dead_zone_width_rad: {distribution: uniform, min: 0.0125, max: 0.05}
  actuator.slope: {distribution: normal, mean: 1.12, sigma: 0.1, min: 0.9, max: 1.35}
  initial_state.alpha_deg: {distribution: normal, mean: 0.0, sigma: 1.0, min: -3.0, max: 3.0}
  initial_state.r_deg_s: {distribution: uniform, min: -5.0, max: 5.0}
  reference[0].value_deg: {distribution: uniform, min: 2.0, max: 8.0}
  reference[2].value_deg_s: 12.5
faults:
  - surface: {distribution: choice, values: [left_elevon, right_elevon, pitch_flap, left_amt, right_amt]}
    type: {distribution: choice, values: [stuck, hardover, float, loss_of_effectiveness, bias, rate_degradation, deadzone_growth, oscillation]}
    at_s: {distribution: uniform, min: 0.5, max: 1.5}
    duration_s: {distribution: choice, values: [0.0, 0.3]}
    angle_deg: {distribution: uniform, min: 0.0, max: 20.0}
    direction: {distribution: choice, values: [latched, upper, lower]}
    factor: {distribution: uniform, min: 0.1, max: 0.9}
    bias_deg: {distribution: uniform, min: -3.0, max: 3.0}
    growth_deg: {distribution: uniform, min: 0.0, max: 2.0}
    amplitude_deg: {distribution: uniform, min: 0.5, max: 3.0}
    frequency_hz: {distribution: uniform, min: 1.0, max: 5.0}
    mode: {distribution: choice, values: [liquid, solid]}
  - {surface: pitch_flap, type: deadzone_growth, at_s: 0.0, growth_deg: {distribution: uniform, min: 0.0, max: 1.0}}
envelope_period_s: 0.05
departure: {max_abs_alpha_deg: 15.0, max_abs_beta_deg: 10.0, max_abs_p_deg_s: 60.0}
worst:
  metrics: [rms.alpha_deg, rms.beta_deg, max_abs.p_deg_s]
  runs_per_metric: 2
