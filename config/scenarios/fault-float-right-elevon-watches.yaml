# Right elevon floating from t = 8 s, wls reconfiguring from detection, with the limit-watches table
# (docs/FDIR.md): its gross-residual trip isolates the elevon 3 steps after the onset, before the
# residual test classifies it, which then switches the allocator to wls_fault_tolerant; envelope
# watches on aircraft_state stay quiet.
name: fault-float-right-elevon-watches
description: right elevon floating at t = 8 s, wls, reconfiguration from detection and the limit-watches table
aircraft: ice101
actuator: deadzone
allocator: wls
reconfiguration: detected    # none | truth | detected: what the allocator flies around faults from (SPEC 5)
fdir: limit-watches          # config/fdir/limit-watches.yaml: default detection and a watch table
controller: adaptive_nn
duration_s: 20.0
step_s: 0.001
initial_state: {alpha_deg: 0, beta_deg: 0, p_deg_s: 0, q_deg_s: 0, r_deg_s: 0}
reference:
  - {channel: alpha, value_deg: 5.0, start_s: 7.0, end_s: 13.0}
  - {channel: beta, value_deg: 0.0, start_s: 0.0, end_s: 20.0}
  - {channel: p, value_deg_s: 10.0, start_s: 6.0, end_s: 16.0}
faults:
  - {surface: right_elevon, type: float, at_s: 8.0, id: float-right-elevon}
