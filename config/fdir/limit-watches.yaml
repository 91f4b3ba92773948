# As default.yaml, plus a watch table (docs/FDIR.md): the angle-of-attack and roll-rate envelope
# raise events; a gross residual on a surface isolates it at once as floating (no effect), so that
# the allocator flies around it before the classifier has named the fault; and once the classifier
# finds the right elevon without effect, the allocator switches to wls_fault_tolerant.
description: default detection, envelope events and gross-residual trips
mode: active                        # active | passive (report only) | disabled
detection:
  residual_threshold_deg: 0.05      # |measured - model| above this fails a step
  persistence_steps: 10             # failing steps in a row before a detection (10 ms at dt = 1 ms)
  recovery_steps: 200               # informative matching steps in a row before a recovery
  still_threshold_deg: 0.00001      # a surface that moved at most this in a step did not move
  zero_tolerance_deg: 0.00001       # within this of 0: trailing at zero (floating)
  stop_tolerance_deg: 0.01          # within this of a limit: at the stop
  fit_tolerance: 0.05               # loss of effectiveness: relative misfit of measured = k model allowed
  full_rate_fraction: 0.95          # a step of at least this fraction of the rate limit is a full-rate slew
watches:
  # The envelope: aircraft_state of the step judged (stale after 5 ms of sim time without one).
  - {name: alpha_envelope, topic: fcs/aircraft_state, field: "x[0]", comparison: abs_gt, limit_deg: 12,
     persistence_steps: 20, stale_age_ms: 5, action: envelope_warning}
  - {name: roll_rate_envelope, topic: fcs/aircraft_state, field: "x[2]", comparison: abs_gt, limit_deg_s: 60,
     persistence_steps: 20, stale_age_ms: 5, action: envelope_warning}
  # Gross residuals: 2 deg off the healthy model for 3 steps (the classifier needs 10 above 0.05 deg).
  - {name: left_elevon_trip, topic: fcs/surface_diagnosis, field: "residual_rad[0]", comparison: abs_gt,
     limit_deg: 2, persistence_steps: 3, stale_age_ms: 0, action: isolate_left_elevon}
  - {name: right_elevon_trip, topic: fcs/surface_diagnosis, field: "residual_rad[1]", comparison: abs_gt,
     limit_deg: 2, persistence_steps: 3, stale_age_ms: 0, action: isolate_right_elevon}
  - {name: pitch_flap_trip, topic: fcs/surface_diagnosis, field: "residual_rad[2]", comparison: abs_gt,
     limit_deg: 2, persistence_steps: 3, stale_age_ms: 0, action: isolate_pitch_flap}
  - {name: left_amt_trip, topic: fcs/surface_diagnosis, field: "residual_rad[3]", comparison: abs_gt,
     limit_deg: 2, persistence_steps: 3, stale_age_ms: 0, action: isolate_left_amt}
  - {name: right_amt_trip, topic: fcs/surface_diagnosis, field: "residual_rad[4]", comparison: abs_gt,
     limit_deg: 2, persistence_steps: 3, stale_age_ms: 0, action: isolate_right_amt}
  # The classifier's own finding (this step's diagnosis as the detector made it).
  - {name: right_elevon_lost, topic: fcs/surface_diagnosis, field: "effectiveness[1]", comparison: lt,
     limit: 0.5, persistence_steps: 1, stale_age_ms: 0, action: fault_tolerant_allocator}
actions:
  - {name: envelope_warning, type: event, severity: warning, cooldown_ms: 1000}
  - {name: isolate_left_elevon, type: reconfigure, severity: error, surface: left_elevon, condition: floating, cooldown_ms: 0}
  - {name: isolate_right_elevon, type: reconfigure, severity: error, surface: right_elevon, condition: floating, cooldown_ms: 0}
  - {name: isolate_pitch_flap, type: reconfigure, severity: error, surface: pitch_flap, condition: floating, cooldown_ms: 0}
  - {name: isolate_left_amt, type: reconfigure, severity: error, surface: left_amt, condition: floating, cooldown_ms: 0}
  - {name: isolate_right_amt, type: reconfigure, severity: error, surface: right_amt, condition: floating, cooldown_ms: 0}
  - {name: fault_tolerant_allocator, type: switch_allocator, severity: warning, allocator: wls_fault_tolerant, cooldown_ms: 0}
