drives:
  resistance: 0.4
  inductance: 0.004
  resistance: 0.5
