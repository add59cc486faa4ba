propeller:
  k_t: 50
