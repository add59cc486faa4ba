mission:
  type: path
  path:
    points: [[0, 0, 0], [50, 0, 0]]
    speed: 10
    speed_max: 12
