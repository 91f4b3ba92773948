description: active-set weighted least squares, gamma 1e6
type: wls
weights_B: [1.0, 1.0, 1.0, 1.0, 1.0]
wls:
  W_u: [1.0, 1.0, 1.0, 1.0, 1.0]
  W_v: [1.0, 1.0, 1.0]
  gamma: 1.0e6
  u_desired_deg: [0, 0, 0, 0, 0]
  max_iterations: 100
