name: fig4_sweep_5deg_1hz
description: >
  Paper Fig. 4, curve 2: the thrust axis follows a 5 deg, 1 Hz sine (a point of the sweep) in the vertical plane,
  with dry-friction and back-EMF feed-forward in the motor servo loops (K_y = 400 V/rad).
  Error statistics start after the first period (1 s).
mission: {type: open_loop}
controller:
  servo: {friction_compensation: true, back_emf_feedforward: true}
  open_loop:
    prop_mode: thrust
    thrust0: 25
    thrust1: 25
    deflection_mode: sine
    sine_amplitude_deg: 5
    sine_frequency: 1.0
    sine_azimuth_deg: 0
simulation: {duration: 10}
metrics: {axis_error_start: 1.0}
criteria: {axis_error_max_deg: 0.5}
