mission:
  type: dock
  dock:
    target: [50, 20, -50]
    final_heading_policy: sideways
