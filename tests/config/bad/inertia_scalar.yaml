vehicle:
  inertia: 10
