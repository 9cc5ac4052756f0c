pipe:
  length_m: 85.0
  length_m: 86.0
