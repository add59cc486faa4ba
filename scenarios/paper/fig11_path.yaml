name: fig11_path
description: >
  Paper Fig. 11: motion along a 3-D trajectory with climbing and turning, flown with the X0 component
  of velocity held at 1 m/s as in the paper. The path weaves left and right in the horizontal plane
  (z = -6 sin(2 pi x / 60 m), heading swings up to +-32 deg, smallest turn radius 15.2 m) while it
  climbs steadily at 2.5 deg (y = x tan 2.5 deg, 5.2 m over 120 m). At 1 m/s along X0 this vehicle
  can climb at most about 3 deg (docs/guidance.md §6). The vehicle starts on the path, aligned with its
  first segment (heading 31.9 deg). Metric: max 3-D distance from the planned path.
initial: {position: [0, 0, 0], heading_deg: 31.9, pitch_deg: 0, speed: 1.0}
mission:
  type: path
  path:
    kind: polyline
    speed_mode: x0_component
    speed: 1.0
    points:
      [[0.0, 0.000, -0.000],
      [2.0, 0.087, -1.247],
      [4.0, 0.175, -2.440],
      [6.0, 0.262, -3.527],
      [8.0, 0.349, -4.459],
      [10.0, 0.437, -5.196],
      [12.0, 0.524, -5.706],
      [14.0, 0.611, -5.967],
      [16.0, 0.699, -5.967],
      [18.0, 0.786, -5.706],
      [20.0, 0.873, -5.196],
      [22.0, 0.961, -4.459],
      [24.0, 1.048, -3.527],
      [26.0, 1.135, -2.440],
      [28.0, 1.223, -1.247],
      [30.0, 1.310, -0.000],
      [32.0, 1.397, 1.247],
      [34.0, 1.484, 2.440],
      [36.0, 1.572, 3.527],
      [38.0, 1.659, 4.459],
      [40.0, 1.746, 5.196],
      [42.0, 1.834, 5.706],
      [44.0, 1.921, 5.967],
      [46.0, 2.008, 5.967],
      [48.0, 2.096, 5.706],
      [50.0, 2.183, 5.196],
      [52.0, 2.270, 4.459],
      [54.0, 2.358, 3.527],
      [56.0, 2.445, 2.440],
      [58.0, 2.532, 1.247],
      [60.0, 2.620, 0.000],
      [62.0, 2.707, -1.247],
      [64.0, 2.794, -2.440],
      [66.0, 2.882, -3.527],
      [68.0, 2.969, -4.459],
      [70.0, 3.056, -5.196],
      [72.0, 3.144, -5.706],
      [74.0, 3.231, -5.967],
      [76.0, 3.318, -5.967],
      [78.0, 3.406, -5.706],
      [80.0, 3.493, -5.196],
      [82.0, 3.580, -4.459],
      [84.0, 3.668, -3.527],
      [86.0, 3.755, -2.440],
      [88.0, 3.842, -1.247],
      [90.0, 3.929, -0.000],
      [92.0, 4.017, 1.247],
      [94.0, 4.104, 2.440],
      [96.0, 4.191, 3.527],
      [98.0, 4.279, 4.459],
      [100.0, 4.366, 5.196],
      [102.0, 4.453, 5.706],
      [104.0, 4.541, 5.967],
      [106.0, 4.628, 5.967],
      [108.0, 4.715, 5.706],
      [110.0, 4.803, 5.196],
      [112.0, 4.890, 4.459],
      [114.0, 4.977, 3.527],
      [116.0, 5.065, 2.440],
      [118.0, 5.152, 1.247],
      [120.0, 5.239, 0.000]]
simulation: {duration: 200, record_rate: 10}
metrics: {cross_track_start: 0}
criteria: {cross_track_max_m: 0.8}
