name: fault-stuck-left-elevon-wls-reconfig
description: left elevon stuck at its position at t = 8 s, wls, reconfiguration on
aircraft: ice101
actuator: deadzone
allocator: wls
reconfiguration: truth
controller: adaptive_nn
duration_s: 20.0
step_s: 0.001
initial_state: {alpha_deg: 0, beta_deg: 0, p_deg_s: 0, q_deg_s: 0, r_deg_s: 0}
reference:
  - {channel: alpha, value_deg: 5.0, start_s: 7.0, end_s: 13.0}
  - {channel: beta, value_deg: 0.0, start_s: 0.0, end_s: 20.0}
  - {channel: p, value_deg_s: 10.0, start_s: 6.0, end_s: 16.0}
faults:
  - {surface: left_elevon, type: stuck, at_s: 8.0, id: stuck-left-elevon}
