mission:
  type: path
  path:
    kind: helix
    helix:
      centre: [1000000, 0, 0]
