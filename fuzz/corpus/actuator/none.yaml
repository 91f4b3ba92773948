description: no input nonlinearity
nonlinearity: none
slope: 1.0
lag_time_constant_s: 0.0
