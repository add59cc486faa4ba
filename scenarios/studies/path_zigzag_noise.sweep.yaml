# Sharp corners on navigation-grade sensors with sensor noise and drive friction spread
# (docs/guidance.md §8.2).
#
# Base: path_zigzag.yaml (level zig-zag with 60-90 deg corners at 1 m/s, corners steered on arcs
# within 0.5 m of the polyline, sensors.profile mems_nav). Each row draws, as
# path_noise_friction.sweep.yaml does for the Fig. 11 path,
#   - the AHRS attitude and gyro noise, uniform from noiseless to a poor MEMS unit, and
#   - the Coulomb friction of the three wrist drives, lognormal with median 0.01 N*m and sigma 0.3.
# sensors.seed gets a value derived from the row (seed_keys), so every row sees its own noise.
description: path_zigzag (60-90 deg corners) on navigation-grade sensors with AHRS noise and drive friction spread
base: path_zigzag.yaml
parameters:
  sensors.ahrs.heading_noise_deg: {uniform: [0.0, 2.0]}
  sensors.ahrs.pitch_noise_deg: {uniform: [0.0, 0.5]}
  sensors.ahrs.roll_noise_deg: {uniform: [0.0, 0.5]}
  sensors.ahrs.gyro_noise_deg_s: {uniform: [0.0, 0.1]}
  drives.coulomb_friction: {lognormal: [-4.60517, 0.3]}
seed_keys: [sensors.seed]
n: 100
seed: 15
metrics: [cross_track_max_m, cross_track_rms_m]
