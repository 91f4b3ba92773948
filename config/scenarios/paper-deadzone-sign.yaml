# The paper's run (SPEC A10): 20 s at 1 ms, alpha_ref 5 deg on [7, 13) s, p_ref 10 deg/s on [6, 16) s.
name: paper-deadzone-sign
description: adaptive NN (pure sign robust term), actuator deadzone
aircraft: ice101
actuator: deadzone
allocator: pseudo_inverse
reconfiguration: none      # none | truth | detected: what the allocator flies around faults from (SPEC 5)
controller: adaptive_nn_sign
duration_s: 20.0
step_s: 0.001
initial_state: {alpha_deg: 0, beta_deg: 0, p_deg_s: 0, q_deg_s: 0, r_deg_s: 0}
reference:
  - {channel: alpha, value_deg: 5.0, start_s: 7.0, end_s: 13.0}
  - {channel: beta, value_deg: 0.0, start_s: 0.0, end_s: 20.0}
  - {channel: p, value_deg_s: 10.0, start_s: 6.0, end_s: 16.0}
faults: []
