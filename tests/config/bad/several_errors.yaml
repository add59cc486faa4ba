vehicle:
  mass: -1
  d2x: abc
simulation:
  dt: 0
