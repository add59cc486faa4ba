controller:
  speed:
    kp: 1e9
