# Pitch flap hard-over at t = 8 s: it slews at 50 deg/s to the limit on the side its command had.
# The paper's run (SPEC A10) with the dead-zone actuator; the fault strikes while alpha_ref = 5 deg
# and p_ref = 10 deg/s are being tracked. docs/FAULTS.md has the whole fault x surface x allocator table.
name: fault-hardover-pitch-flap-wls
description: pitch flap hard-over at t = 8 s (direction latched from the command sign), wls, no reconfiguration
aircraft: ice101
actuator: deadzone
allocator: wls
reconfiguration: none      # none | truth | detected: what the allocator flies around faults from (SPEC 5)
controller: adaptive_nn
duration_s: 20.0
step_s: 0.001
initial_state: {alpha_deg: 0, beta_deg: 0, p_deg_s: 0, q_deg_s: 0, r_deg_s: 0}
reference:
  - {channel: alpha, value_deg: 5.0, start_s: 7.0, end_s: 13.0}
  - {channel: beta, value_deg: 0.0, start_s: 0.0, end_s: 20.0}
  - {channel: p, value_deg_s: 10.0, start_s: 6.0, end_s: 16.0}
faults:
  - {surface: pitch_flap, type: hardover, at_s: 8.0, direction: latched, id: hardover-pitch-flap}
