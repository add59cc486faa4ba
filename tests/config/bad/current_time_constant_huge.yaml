environment:
  current_time_constant: 1e10
