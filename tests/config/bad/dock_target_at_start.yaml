initial:
  position: [50, 20, -50]
mission:
  type: dock
  dock:
    constrained: false
    target: [50, 20, -50]
