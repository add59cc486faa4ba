simulation:
  vehicle_rate: 300
