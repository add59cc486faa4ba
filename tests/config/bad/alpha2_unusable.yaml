wrist:
  alpha2_deg: 30
