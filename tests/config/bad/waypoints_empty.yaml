mission:
  type: waypoints
  waypoints:
    points: []
