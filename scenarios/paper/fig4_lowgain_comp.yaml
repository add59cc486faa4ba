name: fig4_lowgain_comp
description: >
  Paper Fig. 4, curve 2: the thrust axis follows a 10 deg, 0.5 Hz sine in the vertical plane,
  with dry-friction and back-EMF feed-forward in the motor servo loops at a lower amplifier gain K_y = 50 V/rad, where friction matters more.
  Error statistics start after the first period (2 s).
mission: {type: open_loop}
controller:
  servo: {k_y: 50, friction_compensation: true, back_emf_feedforward: true}
  open_loop:
    prop_mode: thrust
    thrust0: 25
    thrust1: 25
    deflection_mode: sine
    sine_amplitude_deg: 10
    sine_frequency: 0.5
    sine_azimuth_deg: 0
simulation: {duration: 10}
metrics: {axis_error_start: 2.0}
