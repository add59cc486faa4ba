name: wobble_noduct
description: >
  The same straight course at full thrust (100 N) with the duct held still: the propeller torque
  Q_T rolls the hull until the metacentric restoring moment balances it, W Y_c sin(roll) = Q_T.
mission: {type: open_loop}
controller:
  duct: {mode: "off"}
  open_loop:
    prop_mode: thrust
    thrust0: 100
    thrust1: 100
    deflection_mode: constant
simulation: {duration: 60}
metrics: {roll_steady_window: 10}
