controller:
  model:
    k_q: 20
