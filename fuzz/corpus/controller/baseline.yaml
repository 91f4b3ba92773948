description: baseline linear controller, same P and G0
type: baseline
k1: 1.5
riccati_J_diagonal: [1, 1, 1, 1, 1]
riccati_max_relative_residual: 1.0e-9
