controller:
  vehicle_model:
    prop_kt: 1e-9
