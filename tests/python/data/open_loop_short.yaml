# Small open-loop run for the Python binding tests: the thrust axis follows a 6 deg, 1 Hz sine
# about a tilted azimuth at constant thrust, duct loop on. Two seconds, 50 rows per second.
name: py_open_loop_short
description: Python binding round-trip scenario (tests/python).
mission: {type: open_loop}
controller:
  servo: {friction_compensation: true, back_emf_feedforward: true}
  open_loop:
    prop_mode: thrust
    thrust0: 20
    thrust1: 20
    deflection_mode: sine
    sine_amplitude_deg: 6
    sine_frequency: 1.0
    sine_azimuth_deg: 30
simulation: {duration: 2}
metrics: {axis_error_start: 0.5}
