# Weighted pseudo-inverse, eq. 13-14: u = W Z^T (Z W Z^T)^-1 v, W = B^-2.
description: weighted pseudo-inverse (minimum ||B u|| with Z u = v)
type: pseudo_inverse
weights_B: [1.0, 1.0, 1.0, 1.0, 1.0]   # A6: B = I
