name: sensor_rate_above_vehicle
simulation:
  vehicle_rate: 100
sensors:
  profile: exact
  ahrs:
    rate: 200
