# Dead zone, eq. 7 with the paper's eq. 48 numbers (SPEC A5).
description: dead zone, slope 1.12, band (-0.025, 0.025) rad
nonlinearity: dead_zone
slope: 1.12
dead_zone_right_rad: 0.025   # z_r
dead_zone_left_rad: 0.025    # z_l (band is -z_l < u < z_r)
lag_time_constant_s: 0.0     # A4
