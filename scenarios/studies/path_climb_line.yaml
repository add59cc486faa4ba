name: path_climb_line
description: >
  The vertical channel on a straight line climbing at 2 deg at 1 m/s on navigation-grade sensors
  (docs/guidance.md §4.2). The low branch of steady flight needs alpha = -2.5 deg there (pitch -0.5 deg:
  the thrust, tilted up to hold the nose against the restoring moment, lifts the hull), inside the
  branch's fold at 2.9 deg of slope; the nose-up branch needs +15 deg of pitch and 4 % more thrust.
initial: {position: [0, 0, 0], heading_deg: 0, pitch_deg: 0, speed: 1.0}
sensors: {profile: mems_nav}
mission:
  type: path
  path:
    kind: polyline
    speed_mode: along_path
    speed: 1.0
    points: [[0, 0, 0], [250, 8.730, 0]]
simulation: {duration: 300, record_rate: 10}
metrics: {cross_track_start: 0}
criteria: {cross_track_max_m: 0.8}
