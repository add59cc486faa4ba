vehicle:
  mass: heavy
