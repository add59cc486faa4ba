wrist:
  branch: 0
