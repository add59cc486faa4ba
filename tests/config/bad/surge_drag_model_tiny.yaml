controller:
  vehicle_model:
    d2x: 0.001
