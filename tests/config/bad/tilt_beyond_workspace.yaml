wrist:
  tilt_max_deg: 50
