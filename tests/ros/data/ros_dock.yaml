name: ros_dock
description: >
  The paper's vehicle from rest at the origin, heading east (X0); swan_ros replaces the mission by
  a docking mission to the pose of the goal it receives on dock_goal (tests/ros).
initial: {position: [0, 0, 0], heading_deg: 0, pitch_deg: 0}
mission:
  type: dock
  dock: {method: broken_line}
simulation: {duration: 400, record_rate: 10}
criteria:
  dock_position_error_m: 0.5
  dock_final_speed_mps: 0.05
