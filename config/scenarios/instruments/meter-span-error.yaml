# A flow meter calibrated 3 % high: the outlet meter reads 1.03 times the flow
# (plant.sensors.<ch>.gain_error, docs/plant.md 5), so the meters differ by 3 % of the flow, and
# by a different amount in m3/s at each operating point.
# On config/prototype-sim.yaml's plant, otherwise experiment 1 (config/scenarios/experiment1.yaml):
# the pump sped up from 0.80 to 0.86 at 200 s, a 1.0e-4 m3/s leak (2 %) at z = 20 m opening over
# 30 s at 600 s, 1200 s in all. The template of a sweep: `leaksim sweep` moves and resizes the
# leak. The leak-free 6 h version is meter-span-error-leak-free-6h.yaml.
duration_s: 1200
seed: 1
pump:
  - {t_s: 0,   speed: 0.80}
  - {t_s: 200, speed: 0.86}
leaks:
  - {t_s: 600, position_m: 20.0, flow_m3s: 1.0e-4, opening_s: 30}
sensors:
  q_out: {gain_error: 0.03}
