name: sensor_latency_fraction
sensors:
  profile: mems_nav
  fix:
    latency: 0.005
