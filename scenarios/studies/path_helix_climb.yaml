name: path_helix_climb
description: >
  Climbing turn: two turns of a vertical helix of radius 10 m climbing 2 m per turn (1.8 deg), flown at
  1 m/s along the path on navigation-grade sensors. The slope is within the low branch of steady flight
  (docs/guidance.md §4.2), so the hull flies with its nose near the path (pitch about -0.6 deg, angle of
  attack -2.6 deg) instead of the nose-up branch (+14 deg pitch) it flew before. Metric: max 3-D distance from
  the planned path.
initial: {position: [0, 0, 10], heading_deg: 0, pitch_deg: 0, speed: 1.0}
sensors: {profile: mems_nav}
mission:
  type: path
  path:
    kind: helix
    speed_mode: along_path
    speed: 1.0
    helix: {centre: [0, 0, 0], radius: 10, climb_per_turn: 2, turns: 2, start_angle_deg: -90, direction: left, axis: vertical}
simulation: {duration: 160, record_rate: 10}
metrics: {cross_track_start: 0}
criteria: {cross_track_max_m: 0.8}
