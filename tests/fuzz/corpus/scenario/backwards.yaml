duration_s: 10.0
pump:
  - {t_s: 5.0, speed: 1.0}
  - {t_s: 1.0, speed: 0.5}
