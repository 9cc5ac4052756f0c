# Robustness of issue 4 (another pump curve and outlet loss). The template of a sweep: experiment 1 (docs/algorithm.md "Experiment 1", its
# operating-point change at 200 s), the leak moved and resized by `leaksim sweep`.
duration_s: 1200
seed: 1
pump:
  - {t_s: 0,   speed: 0.85}
  - {t_s: 200, speed: 0.92}
leaks:
  - {t_s: 600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}
plant:
  upstream: {type: pump, shutoff_head_m: 8.0, quadratic_coeff: 1.1e5}
  downstream: {type: outlet, tank_head_m: 0.5, loss_coeff: 6.0e4}
