vehicle:
  d2x: 1e7
