vehicle:
  mass: 1e300
