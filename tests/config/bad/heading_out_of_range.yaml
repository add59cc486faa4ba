initial:
  heading_deg: 720
