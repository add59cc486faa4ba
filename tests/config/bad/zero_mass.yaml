vehicle:
  mass: 0
