# Robustness of issue 4 (noise x0.5). The template of a sweep: experiment 1 (docs/algorithm.md "Experiment 1", its
# operating-point change at 200 s), the leak moved and resized by `leaksim sweep`.
duration_s: 1200
seed: 1
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
leaks:
  - {t_s: 600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}
sensors:   # half of config/prototype-sim.yaml's noise
  q_in:  {noise_std: 5.0e-6, slow_noise_std: 2.5e-7}
  q_out: {noise_std: 5.0e-6, slow_noise_std: 2.5e-7}
  h_in:  {noise_std: 1.5e-3, slow_noise_std: 1.0e-4}
  h_out: {noise_std: 1.5e-3, slow_noise_std: 1.0e-4}
