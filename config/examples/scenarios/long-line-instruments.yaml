# The 10 km line of config/examples/long-line-sim.yaml with a SCADA's instruments, a variant the
# detector was not tuned on (docs/accuracy.md, "A long line"): heads with 0.15 m of white noise
# (three times the line's nominal), rounded to 0.05 m and held for two samples; both flow meters
# damped with a 4 s time constant and held for two samples; the water cooling from 12 degC to
# 9 degC over the 90 minutes (docs/plant.md 2 and 5). An hour leak-free, then a 2 % leak
# (2.0e-3 m3/s of 0.1) at 5 000 m opened over 30 s, open for 30 minutes. The template of a sweep:
# `leaksim sweep` moves and resizes the leak. Six leak-free hours: long-line-instruments-leak-free-6h.yaml.
duration_s: 5400
seed: 1
leaks:
  - {t_s: 3600, position_m: 5000.0, flow_m3s: 2.0e-3, opening_s: 30}
sensors:
  q_in:  {time_constant_s: 4.0, hold_s: 2.0}
  q_out: {time_constant_s: 4.0, hold_s: 2.0}
  h_in:  {noise_std: 0.15, quantum: 0.05, hold_s: 2.0}
  h_out: {noise_std: 0.15, quantum: 0.05, hold_s: 2.0}
temperature:   # -2 degC/h
  - {t_s: 0,    celsius: 12.0}
  - {t_s: 5400, celsius: 9.0}
