# 3-D path following with sensor noise and a spread of dry friction (docs/sweeps.md, "Studies").
#
# Base: the paper's Fig. 11 path (climbing, weaving polyline at 1 m/s along X0). Each row draws
#   - the AHRS attitude and gyro noise (sensors.ahrs.*_noise_*), uniform from noiseless to a poor
#     MEMS unit, on top of the navigation-grade sensor profile (the controllers fly on the
#     navigation filter's estimate), and
#   - the Coulomb friction of the three wrist drives, lognormal with median 0.01 N*m (the
#     paper's value; mu = ln 0.01 = -4.60517) and sigma 0.3 (about x/÷ 1.35 for one sd).
# sensors.seed gets a value derived from the row (seed_keys), so every row sees its own noise
# sequence.
description: fig11_path on navigation-grade sensors with AHRS noise and drive friction spread
base: ../paper/fig11_path.yaml
parameters:
  sensors.profile: [mems_nav]
  sensors.ahrs.heading_noise_deg: {uniform: [0.0, 2.0]}
  sensors.ahrs.pitch_noise_deg: {uniform: [0.0, 0.5]}
  sensors.ahrs.roll_noise_deg: {uniform: [0.0, 0.5]}
  sensors.ahrs.gyro_noise_deg_s: {uniform: [0.0, 0.1]}
  drives.coulomb_friction: {lognormal: [-4.60517, 0.3]}
seed_keys: [sensors.seed]
n: 100
seed: 11
metrics: [cross_track_max_m, cross_track_rms_m]
