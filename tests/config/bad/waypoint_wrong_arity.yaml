mission:
  type: waypoints
  waypoints:
    points: [[1, 2], [3, 4, 5]]
