# Weighted least squares by active set (QCAT wls_alloc), tuned to fly around one broken surface:
#   min ||W_u (u - u_d)||^2 + gamma ||W_v (Z u - v)||^2 within the position and per-step rate box
# (SPEC §5; W_u, W_v and u_d are the objective's own choices, the solver is the same as wls.yaml).
#
# Why these numbers (docs/FAULTS.md, "The fault-tolerant wls preset", has the sweep):
# - W_v yaw 5.5: yaw is the scarce axis (only the AMTs give yaw without large roll, and they deflect
#   only in [0, 60] deg, SPEC A1 / eq. 46). When the per-step rate box or a fault leaves the surfaces
#   short, this allocator gives up roll before yaw, so the elevons' adverse yaw (and the sideslip it
#   lets build) holds beta. With wls.yaml's equal weights every AMT stuck / float / hard-over at
#   t = 8 s in paper-deadzone diverges; with W_v yaw 5 to 10 (swept with AMT biases 0 to 20 deg) all
#   20 surface x fault cases stay bounded (|alpha| < 30 deg, |beta| < 10 deg), reconfiguration on and
#   off. At 4.75 and below some AMT cases diverge; 5.5 keeps a little room above that edge.
# - u_desired 3.5 deg on both AMTs (split pre-deflection): the AMTs rest just outside the dead band
#   (z = 0.025 rad = 1.43 deg, eq. 48), so at trim each has live travel both ways; the pitch-down
#   moment of the bias is trimmed by the elevons and the flap (the tips' roll and yaw cancel). It does
#   not keep them off 0 in the roll manoeuvre (0.2 and 1.5 deg at t = 8 s): boundedness comes from the
#   yaw weight, not from the bias. With it,
#   reconfiguration lowers the closed-loop allocation error for every stuck and hard-over case (the
#   smallest gain: 0.4 %, left elevon stuck); with no bias the left elevon stuck at its onset value is
#   0.7 % worse with reconfiguration on (W_v yaw 5). At W_v yaw 5 to 5.5, biases of 4.5 deg and more
#   (swept to 20 deg) keep the loop bounded, but the right AMT stuck at its onset value then shows a
#   higher allocation error with it on.
# - The price, without any fault: RMS p error 2.4 deg/s against wls.yaml's 0.87 (roll is traded for yaw
#   on every step the rate box binds). The paper scenarios keep their own allocator.
description: active-set weighted least squares, gamma 1e6, yaw-priority W_v, AMTs pre-deflected 3.5 deg
type: wls
weights_B: [1.0, 1.0, 1.0, 1.0, 1.0]   # the controller design's W = B^-2 (eq. 16), as wls.yaml
wls:
  W_u: [1.0, 1.0, 1.0, 1.0, 1.0]       # per surface, 1/rad: no surface preferred
  W_v: [1.0, 1.0, 5.5]                 # roll, pitch, yaw, s^2/rad: yaw error costs 5.5x (30x squared)
  gamma: 1.0e6
  u_desired_deg: [0, 0, 0, 3.5, 3.5]   # left_elevon, right_elevon, pitch_flap, left_amt, right_amt
  max_iterations: 100
