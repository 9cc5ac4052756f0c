# A flow meter calibrated 3 % high: the outlet meter reads 1.03 times the flow
# (plant.sensors.<ch>.gain_error, docs/plant.md 5), so the meters differ by 3 % of the flow, and
# by a different amount in m3/s at each operating point.
# Leak-free for 6 h on config/prototype-sim.yaml's plant, with an operating-point change every
# 30 to 60 minutes (pump speed steps within 0.75-0.90: a fixed pseudo-random sequence, 0.01
# resolution, each change at least 0.03, the same in every *-leak-free-6h.yaml of this
# directory). The detector must raise no alarm. The leak template is meter-span-error.yaml.
duration_s: 21600
seed: 2
pump:
  - {t_s:     0, speed: 0.80}
  - {t_s:  2700, speed: 0.83}
  - {t_s:  5760, speed: 0.86}
  - {t_s:  7800, speed: 0.75}
  - {t_s: 10260, speed: 0.90}
  - {t_s: 12540, speed: 0.82}
  - {t_s: 15360, speed: 0.75}
  - {t_s: 18420, speed: 0.79}
sensors:
  q_out: {gain_error: 0.03}
