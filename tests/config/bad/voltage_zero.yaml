drives:
  voltage_limit: 0
