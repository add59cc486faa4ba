mission:
  type: waypoints
  waypoints:
    points:
      - [20, 0, 0]
      - [22, 40, 0]
