simulation:
  dt: -0.001
