# As default.yaml, and once a fault is detected the allocator switches to wls_fault_tolerant, so that
# the nominal flight keeps plain wls's roll tracking (docs/FDIR.md).
description: default detection; switch to wls_fault_tolerant at the first detection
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
response:
  allocator: wls_fault_tolerant     # switch to this allocator preset at the first detection
