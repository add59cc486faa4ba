wrist:
  alpha1_deg: 0
