controller:
  speed:
    thrust_max: 1e6
