drives:
  resistance: 1e5
