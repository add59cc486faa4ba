environment:
  current_profile:
    - [-1000000, 0.1, 0, 0]
    - [0, 0.2, 0, 0]
