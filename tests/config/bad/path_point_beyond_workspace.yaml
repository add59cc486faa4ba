mission:
  type: path
  path:
    points: [[0, 0, 0], [0, 0, -150000]]
