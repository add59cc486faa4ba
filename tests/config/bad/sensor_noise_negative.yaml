name: sensor_noise_negative
sensors:
  roll_noise_deg: -0.5
