controller:
  model:
    duct_drag: 5e-324
