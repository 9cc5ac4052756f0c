# Six leak-free hours of long-line-instruments.yaml's line and instruments, the water cooling
# from 12 degC to 9 degC over three hours and warming to 13 degC over the next three: no alarm
# (tests/hil/test_long_line.cpp).
duration_s: 21600
seed: 1
sensors:
  q_in:  {time_constant_s: 4.0, hold_s: 2.0}
  q_out: {time_constant_s: 4.0, hold_s: 2.0}
  h_in:  {noise_std: 0.15, quantum: 0.05, hold_s: 2.0}
  h_out: {noise_std: 0.15, quantum: 0.05, hold_s: 2.0}
temperature:
  - {t_s: 0,     celsius: 12.0}
  - {t_s: 10800, celsius: 9.0}
  - {t_s: 21600, celsius: 13.0}
