mission:
  type: path
  path:
    sample_spacing: 0.01
    points: [[0, 0, 0], [100000, 0, 0], [100000, 0, 100000]]
