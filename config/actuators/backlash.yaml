# Backlash, eq. 10 with the paper's numbers (SPEC A5): phi = 1.25, Z_r = 1/57.3 rad, Z_l = -1/57.3 rad.
description: backlash, slope 1.25, gap +-1/57.3 rad
nonlinearity: backlash
slope: 1.25
backlash_right_rad: 0.017452006980802792    # Z_r = 1/57.3
backlash_left_rad: -0.017452006980802792    # Z_l = -1/57.3
backlash_initial_output_rad: 0.0            # A5: output starts at 0
lag_time_constant_s: 0.0                    # A4
