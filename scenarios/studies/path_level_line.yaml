name: path_level_line
description: >
  The vertical channel on a straight level line (docs/guidance.md §4.2): 250 m along X0 at 1 m/s,
  started 0.5 m below the line, on navigation-grade sensors. Steady level flight has two equilibria,
  alpha = 0 and alpha = +-12 deg (nose up or down, thrust tilted against the cross-flow); before this
  change the hull settled on the second one (+11.6 deg here). Now the pitch converges to the line's
  slope (0) and the thrust to the surge drag d2x u^2 = 25 N.
initial: {position: [0, -0.5, 0], heading_deg: 0, pitch_deg: 0, speed: 1.0}
sensors: {profile: mems_nav}
mission:
  type: path
  path:
    kind: polyline
    speed_mode: along_path
    speed: 1.0
    points: [[0, 0, 0], [250, 0, 0]]
simulation: {duration: 300, record_rate: 10}
metrics: {cross_track_start: 0}
criteria: {cross_track_max_m: 0.8}
