# A short allocator comparison on paper-backlash with the backlash gaps dispersed, for the tests.
name: ci-backlash
description: backlash gaps and slope on paper-backlash, three allocators, 2 s runs
base_scenario: paper-backlash
duration_s: 2.0
variants:
  - {name: pinv, allocator: pseudo_inverse}
  - {name: wls, allocator: wls, reconfiguration: truth}
  - {name: wls_ft, allocator: wls_fault_tolerant, reconfiguration: truth}
dispersions:
  actuator.backlash_right_rad: {distribution: uniform, min: 0.005, max: 0.035}
  actuator.backlash_left_rad: {distribution: uniform, min: -0.035, max: -0.005}
  actuator.slope: {distribution: uniform, min: 1.0, max: 1.5}
  initial_state.beta_deg: {distribution: uniform, min: -2.0, max: 2.0}
faults:
  - surface: {distribution: choice, values: [left_amt, right_amt]}
    type: {distribution: choice, values: [stuck, float, backlash_growth]}
    at_s: {distribution: uniform, min: 0.2, max: 1.8}
    growth_deg: {distribution: uniform, min: 0.0, max: 1.0}
envelope_period_s: 0.1
departure: {max_abs_alpha_deg: 15.0, max_abs_beta_deg: 10.0, max_abs_p_deg_s: 60.0}
worst: {metrics: [rms.beta_deg, allocation_error_rms], runs_per_metric: 2}
