description: weighted pseudo-inverse (minimum ||B u|| with Z u = v)
type: pseudo_inverse
weights_B: [1.0, 1.0, 1.0, 1.0, 1.0]
