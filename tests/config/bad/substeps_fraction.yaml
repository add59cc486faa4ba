simulation:
  motor_substeps: 2.5
