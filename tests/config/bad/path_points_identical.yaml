mission:
  type: path
  path:
    points: [[5, 0, 0], [5, 0, 0]]
