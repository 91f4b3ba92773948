# Right AMT floating from t = 8 s; wls_fault_tolerant with reconfiguration zeroes its column.
# The paper's run (SPEC A10) with the dead-zone actuator; the fault strikes at t = 8 s while alpha_ref = 5 deg
# and p_ref = 10 deg/s are being tracked. allocators/wls_fault_tolerant.yaml (yaw-priority W_v, AMTs
# pre-deflected 3.5 deg) keeps it bounded; with allocators/wls.yaml beta diverges. docs/FAULTS.md has the
# whole fault x surface x allocator table.
name: fault-float-right-amt-wls-fault-tolerant-reconfig
description: right AMT float at t = 8 s, wls_fault_tolerant, reconfiguration on
aircraft: ice101
actuator: deadzone
allocator: wls_fault_tolerant
reconfiguration: truth      # none | truth | detected: what the allocator flies around faults from (SPEC 5)
controller: adaptive_nn
duration_s: 20.0
step_s: 0.001
initial_state: {alpha_deg: 0, beta_deg: 0, p_deg_s: 0, q_deg_s: 0, r_deg_s: 0}
reference:
  - {channel: alpha, value_deg: 5.0, start_s: 7.0, end_s: 13.0}
  - {channel: beta, value_deg: 0.0, start_s: 0.0, end_s: 20.0}
  - {channel: p, value_deg_s: 10.0, start_s: 6.0, end_s: 16.0}
faults:
  - {surface: right_amt, type: float, at_s: 8.0, id: float-right-amt}
