# The paper's experiment 1 (docs/algorithm.md "Experiment 1"): the operating point is raised at 200 s (pump
# speed 0.80 -> 0.86, 4.6 -> 4.9 L/s, both heads up); at 600 s a leak of 1.0e-4 m3/s (2 % of the
# flow) opens at z = 20 m (V-1's equivalent position) over 30 s, as the paper's valve did.
duration_s: 1200
seed: 1
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
leaks:
  - {t_s: 600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}
