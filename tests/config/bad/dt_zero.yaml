simulation:
  dt: 0
