initial:
  pitch_deg: 95
