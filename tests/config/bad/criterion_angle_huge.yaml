criteria:
  axis_error_max_deg: 720
