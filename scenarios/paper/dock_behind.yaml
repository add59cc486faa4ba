name: dock_behind
description: >
  Docking to a target behind the start: from (0, 0, 0) with heading = pitch = 0 to the object at
  (-30, 0, 10) (same depth, 31.6 m behind and to the right), arriving with heading phi0 = 0, i.e. the
  vehicle must turn round, fly past the target and come back along X0. Same bounds as Figs. 8/10.
initial: {position: [0, 0, 0], heading_deg: 0, pitch_deg: 0}
mission:
  type: dock
  dock:
    target: [-30, 0, 10]
    constrained: true
    final_heading_deg: 0
    method: broken_line
# The docking completes after keeping station at P0 for mission.dock.hold (120 s by default);
# the dock_* criteria are the worst values over that hold.
simulation: {duration: 400, record_rate: 10}
criteria:
  dock_position_error_m: 0.5
  dock_final_speed_mps: 0.05
  dock_heading_error_deg: 3
