# Robustness of issue 4 (a plant of roughness 1.0e-5 m). The template of a sweep: experiment 1 (docs/algorithm.md "Experiment 1", its
# operating-point change at 200 s), the leak moved and resized by `leaksim sweep`.
duration_s: 1200
seed: 1
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
leaks:
  - {t_s: 600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}
plant:
  friction: {model: swamee_jain, roughness_m: 1.0e-5}
