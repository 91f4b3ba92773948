# The paper's run (SPEC A10) at 2 kHz: 20 s at 0.5 ms, alpha_ref 5 deg on [7, 13) s, p_ref 10 deg/s on
# [6, 16) s. The realtime services tick at 1 / step_s (integration.realtime_2khz, fcs-bench-loop --rate 2000).
name: deadzone-2khz
description: adaptive NN (saturation robust term), actuator deadzone, 2 kHz
aircraft: ice101
actuator: deadzone
allocator: pseudo_inverse
reconfiguration: none      # none | truth | detected: what the allocator flies around faults from (SPEC 5)
controller: adaptive_nn
duration_s: 20.0
step_s: 0.0005
initial_state: {alpha_deg: 0, beta_deg: 0, p_deg_s: 0, q_deg_s: 0, r_deg_s: 0}
reference:
  - {channel: alpha, value_deg: 5.0, start_s: 7.0, end_s: 13.0}
  - {channel: beta, value_deg: 0.0, start_s: 0.0, end_s: 20.0}
  - {channel: p, value_deg_s: 10.0, start_s: 6.0, end_s: 16.0}
faults: []
