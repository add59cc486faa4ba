simulation:
  record_rate: 0
