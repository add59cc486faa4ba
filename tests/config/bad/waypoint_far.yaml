mission:
  type: waypoints
  waypoints:
    points:
      - [10, 0, 0]
      - [-250000, 0, 0]
