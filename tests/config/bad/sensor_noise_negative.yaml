name: sensor_noise_negative
sensors:
  profile: mems_nav
  ahrs:
    roll_noise_deg: -0.5
