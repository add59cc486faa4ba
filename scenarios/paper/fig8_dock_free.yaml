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
    # The paper flies mode 1 on the straight line of sight; its first leg climbs 20 m at 31 deg,
    # just steeper than the default spiral_climb_deg (30), so the spiral is kept off here.
    spiral_climb_deg: 35
# The docking completes after keeping station at P0 for mission.dock.hold (120 s by default);
# the dock_* criteria are the worst values over that hold.
simulation: {duration: 400, record_rate: 10}
criteria:
  dock_position_error_m: 0.5
  dock_final_speed_mps: 0.05
