vehicle:
  mass: 80
   d2x: 25
