environment:
  seed: 99999999999
