# Robustness of issue 4 (a flow-meter offset of 0.1 % of the flow). The template of a sweep: experiment 1 (docs/algorithm.md "Experiment 1", its
# operating-point change at 200 s), the leak moved and resized by `leaksim sweep`.
duration_s: 1200
seed: 1
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
leaks:
  - {t_s: 600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}
sensors:
  q_in: {bias: 4.6e-6}         # 0.1 % of 4.6 L/s: alone it would move the paper's z by ~3 m
