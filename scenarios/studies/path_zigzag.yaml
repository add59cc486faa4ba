name: path_zigzag
description: >
  Level zig-zag of seven 20 m segments whose headings are 0, 60, -15, 75, -15, 60 and 0 deg, so its
  corners turn by 60, 75, 90, 90, 75 and 60 deg, flown at 1 m/s on navigation-grade sensors. Every
  corner is steered on an arc within corner_deviation (0.5 m) of the polyline (docs/guidance.md
  §8.1); the deviation is measured from the polyline itself. A corner sharper than about 104 deg
  at 1 m/s is refused before the run with the radius it needs.
initial: {position: [0, 0, 0], heading_deg: 0, pitch_deg: 0, speed: 1.0}
sensors: {profile: mems_nav}
mission:
  type: path
  path:
    kind: polyline
    speed_mode: along_path
    speed: 1.0
    points:
      [[0.000, 0.000, 0.000],
      [20.000, 0.000, 0.000],
      [30.000, 0.000, -17.321],
      [49.319, 0.000, -12.144],
      [54.495, 0.000, -31.463],
      [73.813, 0.000, -26.286],
      [83.813, 0.000, -43.607],
      [103.813, 0.000, -43.607]]
simulation: {duration: 200, record_rate: 10}
metrics: {cross_track_start: 0}
criteria: {cross_track_max_m: 0.8}
