mission:
  type: dock
  dock:
    target: [50, -40, -10]
    spiral_radius: 0
