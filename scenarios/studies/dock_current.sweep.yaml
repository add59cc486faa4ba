# Docking under a transverse current (docs/sweeps.md, "Studies").
#
# Base: the paper's docking mission 2 (Figs. 8/10, final heading +90 deg): from (0, 0, 0) to the
# object at P0 = (50, 20, -50). In the horizontal plane (X0, -Z0) the straight line from the start
# to P0 has bearing +45 deg, direction (X0, Z0) = (1, -1)/sqrt(2). The current is horizontal and
# perpendicular to that line: (X0, Y0, Z0) = speed * (1, 0, 1)/sqrt(2), i.e. bearing -45 deg in
# the (X0, -Z0) plane, pushing the vehicle to the right of the start-P0 line (clockwise of its
# course). Its speed is uniform on [0, 0.5] m/s; the current is constant (current_sigma = 0), so
# no per-row seed is needed.
description: fig8_dock_plus90 under a constant transverse current, speed uniform on 0-0.5 m/s
base: ../paper/fig8_dock_plus90.yaml
parameters:
  environment.current:
    direction: [1, 0, 1]
    magnitude: {uniform: [0.0, 0.5]}
n: 200
seed: 20240607
metrics: [dock_position_error_m, dock_final_speed_mps, dock_heading_error_deg, dock_time_s]
