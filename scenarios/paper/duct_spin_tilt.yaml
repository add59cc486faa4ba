name: duct_spin_tilt
description: >
  Duct spin at tilt: full thrust with the duct spinning for torque balance while the thrust axis
  is held at a 20 deg tilt (delta_r = 20 deg). The exact three-term command keeps the axis on the
  request while each motor turns through whole revolutions.
mission: {type: open_loop}
controller:
  open_loop:
    prop_mode: thrust
    thrust0: 100
    thrust1: 100
    deflection_mode: constant
    delta_d_deg: 0
    delta_r_deg: 20
simulation: {duration: 20}
metrics: {axis_error_start: 3.0}
criteria: {axis_error_max_deg: 0.5}
