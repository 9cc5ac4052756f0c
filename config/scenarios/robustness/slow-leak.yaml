# Robustness: a leak that opens over ten minutes (a crack that grows), on experiment 1 (docs/algorithm.md
# "Experiment 1": the operating point raised at 200 s). The leak begins at 600 s and reaches its full
# size at 1200 s, so that the learner, 60 s behind the data, sees it grow for minutes before the alarm
# (docs/algorithm.md, "A step in the balance"). The template of a sweep: `leaksim sweep` moves and
# resizes the leak.
duration_s: 1800
seed: 1
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
leaks:
  - {t_s: 600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 600}
