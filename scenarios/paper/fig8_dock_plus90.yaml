name: fig8_dock_plus90
description: >
  Paper Figs. 8 and 10, mode 2: dock with final heading phi0 = +pi/2. From (0, 0, 0) with heading = pitch = 0 to
  the object at (50, 20, -50) (world Y up: 20 m above the start), stopping at P0.
initial: {position: [0, 0, 0], heading_deg: 0, pitch_deg: 0}
mission:
  type: dock
  dock:
    target: [50, 20, -50]
    constrained: true
    final_heading_deg: 90
    method: broken_line
# The docking completes after keeping station at P0 for mission.dock.hold (120 s by default);
# the dock_* criteria are the worst values over that hold.
simulation: {duration: 400, record_rate: 10}
criteria:
  dock_position_error_m: 0.5
  dock_final_speed_mps: 0.05
  dock_heading_error_deg: 3
