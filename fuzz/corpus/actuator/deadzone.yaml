description: dead zone, slope 1.12, band (-0.025, 0.025) rad
nonlinearity: dead_zone
slope: 1.12
dead_zone_right_rad: 0.025
dead_zone_left_rad: 0.025
lag_time_constant_s: 0.0
