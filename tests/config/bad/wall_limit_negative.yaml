simulation:
  wall_time_limit: -1
