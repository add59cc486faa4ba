name: sensor_profile_unknown
sensors:
  profile: perfect
