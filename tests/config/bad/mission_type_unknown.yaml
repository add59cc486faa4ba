mission:
  type: teleport
