mission:
  type: dock
  dock:
    target: [50, 20, -50]
    constrained: false
    final_heading_policy: into_current
