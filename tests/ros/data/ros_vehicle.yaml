name: ros_vehicle
description: >
  The paper's vehicle from rest at the origin, heading east (X0), flown at the vehicle level by a
  ROS client through swan_ros (tests/ros). The mission block is not flown under vehicle-level
  control; it is open loop so that nothing of SWAN's guidance is implied.
initial: {position: [0, 0, 0], heading_deg: 0, pitch_deg: 0}
mission: {type: open_loop}
simulation: {duration: 60, record_rate: 10}
