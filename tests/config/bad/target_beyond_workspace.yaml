mission:
  type: dock
  dock:
    target: [200000, 0, -50]
