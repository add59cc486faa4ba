name: current_profile_not_increasing
environment:
  current_profile:
    - [-10, 0.2, 0, 0]
    - [-12, 0.1, 0, 0]
