wrist:
  alpha1_deg: 20
