# Robustness of issue 4 (noise x3, white and slow). The template of a sweep: experiment 1 (docs/algorithm.md "Experiment 1", its
# operating-point change at 200 s), the leak moved and resized by `leaksim sweep`.
duration_s: 1200
seed: 1
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
leaks:
  - {t_s: 600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}
sensors:   # three times config/prototype-sim.yaml's noise
  q_in:  {noise_std: 3.0e-5, slow_noise_std: 1.5e-6}
  q_out: {noise_std: 3.0e-5, slow_noise_std: 1.5e-6}
  h_in:  {noise_std: 9.0e-3, slow_noise_std: 6.0e-4}
  h_out: {noise_std: 9.0e-3, slow_noise_std: 6.0e-4}
