# The FDIR's false alarms on paper-none dispersed as the `none` campaign disperses it, without any fault
# (and without that campaign's per-surface degradation from t = 0, which the FDIR would rightly
# report): every detection of these runs is a false alarm. docs/CAMPAIGNS.md runs it 1000 times
# and states the bound on P(a run has a false alarm).
name: fdir-none
kind: fdir
description: paper-none dispersed, no fault, adaptive_nn with config/fdir/default.yaml, for its false alarms
base_scenario: paper-none
variants:
  - {name: adaptive_nn, controller: adaptive_nn, fdir: default}
dispersions:
  # The model. Z_gamma is the aircraft's and the controller is designed from it (as every run of the
  # loop is): these test the conclusions' sensitivity to the model, not a mismatch. The yaw row is
  # SPEC A1's guess (the paper's is lost), so it gets the widest spread.
  aircraft.Z_gamma_scale.r: {distribution: uniform, min: 0.5, max: 1.5}
  aircraft.Z_gamma_scale.p.*: {distribution: normal, mean: 1.0, sigma: 0.1, min: 0.7, max: 1.3}
  aircraft.Z_gamma_scale.q.*: {distribution: normal, mean: 1.0, sigma: 0.1, min: 0.7, max: 1.3}
  # What the controller does not know: f_delta and d of eq. 49 from zero to twice the paper's.
  aircraft.uncertainty_f_delta.gain: {distribution: uniform, min: -0.24, max: 0.0}
  aircraft.disturbance_d.gain_rad: {distribution: uniform, min: 0.0, max: 0.024}
  # Degraded actuators: rate limits down to two thirds of eq. 46's, AMT travel down to 40 deg.
  aircraft.surfaces.left_elevon.rate_limit_deg_s: {distribution: uniform, min: 100, max: 150}
  aircraft.surfaces.right_elevon.rate_limit_deg_s: {distribution: uniform, min: 100, max: 150}
  aircraft.surfaces.pitch_flap.rate_limit_deg_s: {distribution: uniform, min: 33, max: 50}
  aircraft.surfaces.left_amt.rate_limit_deg_s: {distribution: uniform, min: 100, max: 150}
  aircraft.surfaces.right_amt.rate_limit_deg_s: {distribution: uniform, min: 100, max: 150}
  aircraft.surfaces.left_amt.position_max_deg: {distribution: uniform, min: 40, max: 60}
  aircraft.surfaces.right_amt.position_max_deg: {distribution: uniform, min: 40, max: 60}
  # The actuator slope phi +-20 % (the design's phi follows it); each surface's own loss: faults below.
  actuator.slope: {distribution: uniform, min: 0.8, max: 1.2}
  # Not starting trimmed.
  initial_state.alpha_deg: {distribution: normal, mean: 0.0, sigma: 1.0, min: -3.0, max: 3.0}
  initial_state.beta_deg: {distribution: normal, mean: 0.0, sigma: 1.0, min: -3.0, max: 3.0}
  initial_state.p_deg_s: {distribution: normal, mean: 0.0, sigma: 5.0, min: -15.0, max: 15.0}
  initial_state.q_deg_s: {distribution: normal, mean: 0.0, sigma: 2.0, min: -6.0, max: 6.0}
  initial_state.r_deg_s: {distribution: normal, mean: 0.0, sigma: 2.0, min: -6.0, max: 6.0}
  # The reference steps (A10: alpha 5 deg, p 10 deg/s).
  reference[0].value_deg: {distribution: uniform, min: 2.0, max: 8.0}
  reference[2].value_deg_s: {distribution: uniform, min: 5.0, max: 20.0}
envelope_period_s: 0.1                 # alpha, beta, p kept this often for the envelope plots
departure:                             # a run departs when unbounded or a max |error| exceeds these
  max_abs_alpha_deg: 15.0
  max_abs_beta_deg: 10.0
  max_abs_p_deg_s: 60.0
worst:                                 # per variant, the worst runs by each metric, with a re-flyable scenario
  metrics: [rms.alpha_deg, rms.beta_deg, rms.p_deg_s, max_abs.beta_deg, allocation_error_rms]
  runs_per_metric: 3
