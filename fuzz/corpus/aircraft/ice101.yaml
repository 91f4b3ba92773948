name: ice101
description: ICE101 innovative control effectors, eq. 47 with the yaw-rate row of Z_gamma pinned by SPEC A1
M_si:
  - [-0.6344,  0.0027,  0.0,     0.9871,  0.0    ]
  - [ 0.0,    -0.0038,  0.1540,  0.0,    -0.9876 ]
  - [ 0.0,    -8.2125, -0.7849,  0.0,     0.1171 ]
  - [-0.5971,  0.0,     0.0,    -0.5099,  0.0    ]
  - [ 0.0,    -0.8887, -0.0299,  0.0,    -0.0156 ]
Z_gamma_si:
  - [-0.0459, -0.0459, -0.0395, -0.0133, -0.0133]
  - [-0.0047,  0.0047,  0.0,     0.0031, -0.0031]
  - [ 3.7830, -3.7830,  0.0,     1.8255, -1.8255]
  - [-2.5114, -2.5115, -1.9042, -0.9494, -0.9494]
  - [-0.3,     0.3,     0.0,    -1.0,     1.0   ]
surfaces:
  left_elevon:  {position_min_deg: -30, position_max_deg: 30, rate_limit_deg_s: 150, failsafe_position_deg: 0}
  right_elevon: {position_min_deg: -30, position_max_deg: 30, rate_limit_deg_s: 150, failsafe_position_deg: 0}
  pitch_flap:   {position_min_deg: -30, position_max_deg: 30, rate_limit_deg_s: 50,  failsafe_position_deg: 0}
  left_amt:     {position_min_deg: 0,   position_max_deg: 60, rate_limit_deg_s: 150, failsafe_position_deg: 0}
  right_amt:    {position_min_deg: 0,   position_max_deg: 60, rate_limit_deg_s: 150, failsafe_position_deg: 0}
uncertainty_f_delta:
  enabled: true
  gain: -0.12
  yaw_factor: 0.01
disturbance_d:
  enabled: true
  gain_rad: 0.012
  weights: [0.35, 1.0, 0.1, 1.0, 0.0]
