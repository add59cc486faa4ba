environment:
  gravity: 1000
