name: all-fault-types
aircraft: ice101
actuator: backlash
allocator: wls
reconfiguration: truth
controller: adaptive_nn_sign
duration_s: 2.0
step_s: 0.01
initial_state: {alpha_deg: 1, beta_deg: -1, p_deg_s: 0, q_deg_s: 0, r_deg_s: 0}
reference:
  - {channel: alpha, value_deg: 5.0, start_s: 0.5, end_s: 1.5}
faults:
  - {surface: left_elevon, type: stuck, at_s: 0.1, angle_deg: 3.0}
  - {surface: right_elevon, type: hardover, at_s: 0.2, direction: upper, duration_s: 0.3}
  - {surface: pitch_flap, type: bias, at_s: 0.3, bias_deg: 1.5}
  - {surface: left_amt, type: rate_degradation, at_s: 0.4, factor: 0.5}
  - {surface: right_amt, type: deadzone_growth, at_s: 0.5, growth_deg: 1.0}
  - {surface: right_amt, type: backlash_growth, at_s: 1.5, growth_deg: 0.5}
  - {surface: pitch_flap, type: oscillation, at_s: 1.0, amplitude_deg: 1, frequency_hz: 2, mode: solid}
