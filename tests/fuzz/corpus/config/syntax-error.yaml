pipe:
  length_m: [85.0
detector:
