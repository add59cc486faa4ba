vehicle:
  mass: -3
