name: fig8_dock_free
description: >
  Paper Figs. 8 and 10, mode 1: shortest path, no docking constraint. From (0, 0, 0) with heading = pitch = 0 to
  the object at (50, 20, -50) (world Y up: 20 m above the start), stopping at P0.
initial: {position: [0, 0, 0], heading_deg: 0, pitch_deg: 0}
mission:
  type: dock
  dock:
    target: [50, 20, -50]
    constrained: false
    final_heading_deg: 0
    method: broken_line
# The run goes on for 30 s after the mission reports docked, so the metrics are those of a
# vehicle that has stopped and stayed at P0, not of the completion instant.
simulation: {duration: 400, record_rate: 10, hold_after_complete: 30}
criteria:
  dock_position_error_m: 0.5
  dock_final_speed_mps: 0.05
