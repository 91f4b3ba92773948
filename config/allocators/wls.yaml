# Weighted least squares by active set (QCAT wls_alloc):
#   min ||W_u (u - u_d)||^2 + gamma ||W_v (Z u - v)||^2 within the position and per-step rate box.
description: active-set weighted least squares, gamma 1e6
type: wls
weights_B: [1.0, 1.0, 1.0, 1.0, 1.0]   # the controller design's W = B^-2 (eq. 16)
wls:
  W_u: [1.0, 1.0, 1.0, 1.0, 1.0]
  W_v: [1.0, 1.0, 1.0]
  gamma: 1.0e6
  u_desired_deg: [0, 0, 0, 0, 0]
  max_iterations: 100
