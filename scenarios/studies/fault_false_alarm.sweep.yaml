# False alarms of the drive-fault monitor on navigation-grade sensors (docs/faults.md, "False alarms").
#
# Base: the paper's docking mission 2 (fig8_dock_plus90), no fault injected, flown on the
# navigation filter with the mems_nav sensor profile. Each row gets its own sensor noise sequence
# (seed_keys) and a weak transverse current, uniform on 0-0.1 m/s across the start-P0 line (as in
# dock_current.sweep.yaml), so the wrist works through a spread of loads. The metrics are the
# monitor's: whether it decided a fault, and the largest value each test statistic reached over
# its threshold (1 = at the threshold; below 1 everywhere = no alarm, the margin is 1/peak).
description: "fig8_dock_plus90 on mems_nav sensors, no fault injected: the drive monitor false-alarm margin"
base: ../paper/fig8_dock_plus90.yaml
parameters:
  sensors.profile: [mems_nav]
  environment.current:
    direction: [1, 0, 1]
    magnitude: {uniform: [0.0, 0.1]}
seed_keys: [sensors.seed]
n: 200
seed: 2121
metrics: [fault_detected, fault_peak_runaway_time, fault_peak_stuck_time, fault_peak_weak_time, fault_peak_runaway, fault_peak_stuck, fault_peak_weak, dock_position_error_m]
