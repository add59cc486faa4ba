mission:
  type: path
  path:
    kind: polyline
    points: [[0, 0, 0], [10, 30, 0]]
    speed: 1.0
