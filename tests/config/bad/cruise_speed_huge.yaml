mission:
  dock:
    cruise_speed: 100
