initial:
  position: [0, -300000, 0]
