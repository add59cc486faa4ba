controller:
  guidance:
    level_pitch_gain: -1e7
