name: fault_motor_out_of_range
drives:
  fault_motor: 4
  fault_time: 20
