# 3-D path following with sensor noise and a spread of dry friction (docs/sweeps.md, "Studies").
#
# Base: the paper's Fig. 11 path (climbing, weaving polyline at 1 m/s along X0). Each row draws
#   - the standard deviations of the attitude and rate sensor noise (sensors.*_noise_*), uniform
#     from noiseless to a poor MEMS unit, and
#   - the Coulomb friction of the three wrist drives, lognormal with median 0.01 N*m (the
#     paper's value; mu = ln 0.01 = -4.60517) and sigma 0.3 (about x/÷ 1.35 for one sd).
# sensors.seed gets a value derived from the row (seed_keys), so every row sees its own noise
# sequence. The sensors.* keys come with the sensor-noise model; on a build without it this
# spec is refused with "not a key of the base scenario".
description: fig11_path with attitude/rate sensor noise and drive friction spread
base: ../paper/fig11_path.yaml
parameters:
  sensors.heading_noise_deg: {uniform: [0.0, 1.0]}
  sensors.pitch_noise_deg: {uniform: [0.0, 0.5]}
  sensors.roll_noise_deg: {uniform: [0.0, 0.5]}
  sensors.rate_noise_deg_s: {uniform: [0.0, 0.5]}
  drives.coulomb_friction: {lognormal: [-4.60517, 0.3]}
seed_keys: [sensors.seed]
n: 100
seed: 11
metrics: [cross_track_max_m, cross_track_rms_m]
