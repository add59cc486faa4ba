mission:
  type: dock
  dock:
    cruise_speed: 8
