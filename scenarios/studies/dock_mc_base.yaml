name: dock_mc_base
description: >
  Base of the docking Monte Carlo studies (dock_mc_*.sweep.yaml): the paper's docking
  mission 2 geometry (from (0, 0, 0), heading = pitch = 0, to P0 = (50, 20, -50), phi0 = +90 deg,
  broken line, default approach), flown on the navigation filter with navigation-grade sensors
  (sensors.profile mems_nav), keeping station at P0 for the 120 s hold. The sweeps override the
  target, phi0, constrained and the current.
initial: {position: [0, 0, 0], heading_deg: 0, pitch_deg: 0}
sensors: {profile: mems_nav}
mission:
  type: dock
  dock:
    target: [50, 20, -50]
    constrained: true
    final_heading_deg: 90
    method: broken_line
    hold: 120
# Long enough for an 80 m target behind the start, the 120 s hold and a re-approach or two.
simulation: {duration: 700, record_rate: 10}
criteria:
  dock_position_error_m: 0.5
  dock_final_speed_mps: 0.05
  dock_heading_error_deg: 3
