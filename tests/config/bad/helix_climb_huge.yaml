mission:
  type: path
  path:
    kind: helix
    helix:
      climb_per_turn: 1e7
