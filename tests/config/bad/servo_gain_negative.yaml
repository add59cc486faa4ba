controller:
  servo:
    k_y: -400
