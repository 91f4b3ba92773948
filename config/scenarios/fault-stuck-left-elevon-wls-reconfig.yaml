# Left elevon stuck at t = 8 s; wls with reconfiguration holds its column fixed where it stuck.
# The paper's run (SPEC A10) with the dead-zone actuator; the fault strikes while alpha_ref = 5 deg
# and p_ref = 10 deg/s are being tracked. docs/FAULTS.md has the whole fault x surface x allocator table.
name: fault-stuck-left-elevon-wls-reconfig
description: left elevon stuck at its position at t = 8 s, wls, reconfiguration on
aircraft: ice101
actuator: deadzone
allocator: wls
reconfiguration: truth       # none | truth | detected: what the allocator flies around faults from (SPEC 5)
controller: adaptive_nn
duration_s: 20.0
step_s: 0.001
initial_state: {alpha_deg: 0, beta_deg: 0, p_deg_s: 0, q_deg_s: 0, r_deg_s: 0}
reference:
  - {channel: alpha, value_deg: 5.0, start_s: 7.0, end_s: 13.0}
  - {channel: beta, value_deg: 0.0, start_s: 0.0, end_s: 20.0}
  - {channel: p, value_deg_s: 10.0, start_s: 6.0, end_s: 16.0}
faults:
  - {surface: left_elevon, type: stuck, at_s: 8.0, id: stuck-left-elevon}   # no angle_deg: frozen where it was
