simulation:
  motor_substeps: 0
