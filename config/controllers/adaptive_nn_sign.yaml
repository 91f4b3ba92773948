# Adaptive RBF neural-network controller, eq. 28-31, pure sign robust term as printed (SPEC A9).
description: adaptive NN, robust term -k2 sgn(eta)
type: adaptive_nn
k1: 1.5                                  # eq. 22
riccati_J_diagonal: [1, 1, 1, 1, 1]      # A7: J = I5
riccati_max_relative_residual: 1.0e-9    # the design refuses a worse P
k2: 2.5                                  # robust gain, rad/s^2
adaptation_gain_Gamma: 5.0               # Gamma = 5 I
rbf:                                     # A8
  nodes: 64
  center_min: -2.5
  center_max: 4.0
  width_b: 0.25
robust_term: sign                        # sign | saturation
boundary_layer_delta: 0.05               # unused by the sign form; kept so both files share one schema
