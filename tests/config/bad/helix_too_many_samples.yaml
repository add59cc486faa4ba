mission:
  type: path
  path:
    kind: helix
    sample_spacing: 0.01
    helix:
      radius: 100000
      turns: 100
