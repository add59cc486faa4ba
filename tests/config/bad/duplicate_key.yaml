vehicle:
  mass: 80
  mass: 81
