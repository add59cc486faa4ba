name: wobble_duct
description: >
  Wobble-free roll: straight course, thrust 50 N then a step to full thrust (100 N) at t = 20 s.
  The duct spins by the torque-balance feed-forward plus the roll feedback loop. Steady roll is
  taken over the last 10 s; the peak over the step window 20-40 s.
mission: {type: open_loop}
controller:
  duct: {mode: feedforward_and_roll_feedback}
  open_loop:
    prop_mode: thrust
    thrust0: 50
    thrust1: 100
    t_step: 20
    deflection_mode: constant
simulation: {duration: 60}
metrics: {roll_steady_window: 10, roll_peak_start: 20, roll_peak_end: 40}
criteria: {roll_steady_max_abs_deg: 0.5}
