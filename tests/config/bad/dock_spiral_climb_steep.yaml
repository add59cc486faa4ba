mission:
  type: dock
  dock:
    target: [50, -40, -10]
    spiral_climb_deg: 75
