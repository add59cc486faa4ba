vehicle:
  inertia: [2, -10, 10]
