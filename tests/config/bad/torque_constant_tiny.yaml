controller:
  model:
    torque_constant: 1e-300
