vehicle:
  inertia: [2, 10]
