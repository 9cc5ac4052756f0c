# Accuracy study (docs/accuracy.md): experiment 1 with one cause of error switched off in the
# plant: the slow (low-frequency) sensor noise only. The template of a sweep (`scripts/accuracy-report`).
duration_s: 1200
seed: 1
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
leaks:
  - {t_s: 600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}
sensors:
  q_in:  {slow_noise_std: 0.0}
  q_out: {slow_noise_std: 0.0}
  h_in:  {slow_noise_std: 0.0}
  h_out: {slow_noise_std: 0.0}
