description: adaptive NN, robust term -k2 sgn(eta)
type: adaptive_nn
k1: 1.5
riccati_J_diagonal: [1, 1, 1, 1, 1]
riccati_max_relative_residual: 1.0e-9
k2: 2.5
adaptation_gain_Gamma: 5.0
rbf:
  nodes: 64
  center_min: -2.5
  center_max: 4.0
  width_b: 0.25
robust_term: sign
boundary_layer_delta: 0.05
