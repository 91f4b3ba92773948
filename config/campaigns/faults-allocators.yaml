# One surface fault per run -- which surface, which kind, when and how bad all drawn -- on the
# dead-zone aircraft, flown with the three allocators: is wls_fault_tolerant's advantage (docs/FAULTS.md,
# measured there at t = 8 s on nominal runs) kept when the fault and the aircraft vary?
# Every distribution is in the unit its parameter's name ends with. docs/CAMPAIGNS.md runs it 1000 times.
name: faults-allocators
description: a random surface fault per run on paper-deadzone, wls_fault_tolerant vs wls (both reconfiguring) vs pseudo_inverse
base_scenario: paper-deadzone
variants:                              # paired differences are against the first
  - {name: wls_fault_tolerant, allocator: wls_fault_tolerant, reconfiguration: truth}
  - {name: wls, allocator: wls, reconfiguration: truth}
  - {name: pseudo_inverse, allocator: pseudo_inverse, reconfiguration: none}
dispersions:
  aircraft.Z_gamma_scale.r: {distribution: uniform, min: 0.5, max: 1.5}     # SPEC A1's yaw row
  aircraft.uncertainty_f_delta.gain: {distribution: uniform, min: -0.24, max: 0.0}
  aircraft.disturbance_d.gain_rad: {distribution: uniform, min: 0.0, max: 0.024}
  actuator.dead_zone_right_rad: {distribution: uniform, min: 0.0125, max: 0.05}
  actuator.dead_zone_left_rad: {distribution: uniform, min: 0.0125, max: 0.05}
  reference[0].value_deg: {distribution: uniform, min: 2.0, max: 8.0}
  reference[2].value_deg_s: {distribution: uniform, min: 5.0, max: 20.0}
faults:
  - surface: {distribution: choice, values: [left_elevon, right_elevon, pitch_flap, left_amt, right_amt]}
    type: {distribution: choice, values: [stuck, hardover, float, loss_of_effectiveness]}
    at_s: {distribution: uniform, min: 2.0, max: 16.0}   # before, during and after the reference steps
    direction: {distribution: choice, values: [upper, lower]}   # hardover
    factor: {distribution: uniform, min: 0.0, max: 0.8}         # loss_of_effectiveness: what is left
envelope_period_s: 0.1
departure:                             # a run departs when unbounded or a max |error| exceeds these
  max_abs_alpha_deg: 15.0
  max_abs_beta_deg: 10.0
  max_abs_p_deg_s: 60.0
worst:
  metrics: [rms.alpha_deg, rms.beta_deg, rms.p_deg_s, max_abs.beta_deg, allocation_error_rms]
  runs_per_metric: 3
