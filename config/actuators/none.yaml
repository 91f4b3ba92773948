# Ideal actuator: gamma = phi u (eq. 6 with zero modelling error).
description: no input nonlinearity
nonlinearity: none
slope: 1.0
lag_time_constant_s: 0.0   # A4: the paper has no actuator dynamics
