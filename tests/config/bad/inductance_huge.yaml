drives:
  inductance: 100
