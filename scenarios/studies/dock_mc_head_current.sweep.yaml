# Monte Carlo docking study (c): preset final heading with a current along the docking
# axis from ahead, up to 0.2 m/s, navigation-grade sensors (mems_nav), 120 s hold, success =
# 0.5 m / 3 deg / 0.05 m/s held for the whole hold.
#
# Base: dock_mc_base.yaml, the paper's mode-2 geometry: from (0, 0, 0) to P0 = (50, 20, -50),
# final heading phi0 = +90 deg, i.e. the vehicle ends pointing along -Z0. A current "from ahead"
# flows against that heading, along +Z0: c = s * (0, 0, 1) with s uniform on [0, 0.2] m/s
# (an exact draw: a direction spec). The start heading is drawn uniform on [-180, 180) deg so the
# rows approach the axis on different broken lines (the docking axis and the current stay fixed
# relative to each other). Each row has its own sensor noise (seed_keys sensors.seed).
description: "preset-heading docking (phi0 = +90 deg) in a current along the docking axis from ahead, 0-0.2 m/s, mems_nav, 120 s hold"
base: dock_mc_base.yaml
parameters:
  environment.current:
    direction: [0, 0, 1]
    magnitude: {uniform: [0.0, 0.2]}
  initial.heading_deg: {uniform: [-180.0, 180.0]}
n: 200
seed: 17
seed_keys: [sensors.seed]
metrics: [dock_position_error_m, dock_heading_error_deg, dock_final_speed_mps, dock_hold_time_s, dock_time_s]
