drives:
  gear_ratio: 1e6
