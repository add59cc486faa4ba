vehicle:
  mass: 80
---
vehicle:
  mass: 90
