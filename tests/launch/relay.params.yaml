relay:
  ros__parameters:
    gain: 3.0
