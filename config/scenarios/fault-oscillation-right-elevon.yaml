# Right elevon oscillates (2 deg, 1.5 Hz, added to its deflection) for 4 s from t = 8 s, then recovers.
# The paper's run (SPEC A10) with the dead-zone actuator; the fault strikes while alpha_ref = 5 deg
# and p_ref = 10 deg/s are being tracked. docs/FAULTS.md has the whole fault x surface x allocator table.
name: fault-oscillation-right-elevon
description: right elevon 2 deg / 1.5 Hz liquid oscillation for 4 s from t = 8 s
aircraft: ice101
actuator: deadzone
allocator: pseudo_inverse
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
  - {surface: right_elevon, type: oscillation, mode: liquid, amplitude_deg: 2.0, frequency_hz: 1.5, at_s: 8.0, duration_s: 4.0, id: osc-right-elevon}
