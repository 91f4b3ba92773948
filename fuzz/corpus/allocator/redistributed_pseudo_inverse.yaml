description: redistributed (cascaded) pseudo-inverse within the position and per-step rate box
type: redistributed_pseudo_inverse
weights_B: [1.0, 1.0, 1.0, 1.0, 1.0]
