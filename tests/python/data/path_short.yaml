# Small 3-D path run for the report tests: a gentle polyline with a slight climb, flown at 1 m/s.
name: py_path_short
mission:
  type: path
  path:
    kind: polyline
    points: [[0, 0, 0], [15, 0.5, -2], [30, 1.0, 0]]
    speed_mode: along_path
    speed: 1.0
simulation: {duration: 20}
