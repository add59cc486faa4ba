name: fig11_path
description: >
  Paper Fig. 11: motion along a 3-D trajectory with climbing and turning. The path is a corkscrew
  about the X0 axis (radius 4 m, 80 m of advance per turn, 1.5 turns), flown with the X0 component
  of velocity held at 1 m/s as in the paper. Metric: max distance from the planned path.
initial: {position: [0, 0, 0], heading_deg: 0, pitch_deg: 0, speed: 1.0}
mission:
  type: path
  path:
    kind: helix
    speed_mode: x0_component
    speed: 1.0
    helix: {axis: x0, centre: [0, 4, 0], radius: 4, climb_per_turn: 80, turns: 1.5, start_angle_deg: 180}
simulation: {duration: 200, record_rate: 10}
metrics: {cross_track_start: 0}
criteria: {cross_track_max_m: 0.8}
