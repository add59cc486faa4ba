wrist:
  limit: sphere
