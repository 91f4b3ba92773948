description: backlash, slope 1.25, gap +-1/57.3 rad
nonlinearity: backlash
slope: 1.25
backlash_right_rad: 0.017452006980802792
backlash_left_rad: -0.017452006980802792
backlash_initial_output_rad: 0.0
lag_time_constant_s: 0.0
