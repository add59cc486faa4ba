environment:
  water_density: 5e3
